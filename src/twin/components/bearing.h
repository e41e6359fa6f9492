// The 5-DoF Sawalhi–Randall bearing–pedestal model with an optional localized defect.
#pragma once

#include <cstdint>
#include <vector>

#include "twin/framework/component.h"
#include "twin/twin_parameters.h"

namespace bt::twin {

/// Equations ([Fan2025] §3.1, Eq. (1), read sign-consistently, docs/model.md; y up, gravity
/// −m·g on every mass, F = radial load downwards):
///   m_s x_s'' + R_s x_s' + K_s (x_s − x_ref(F_b)) + f_x = F_ux
///   m_s y_s'' + R_s y_s' + K_s (y_s − y_ref(F_b)) + f_y = −F_b − m_s g + F_uy,
///   F_b = F·(1 + m·cos θ_s): the load the bearing carries; (x_ref, y_ref) makes the shaft
///   supports carry the shaft's weight and none of F_b at quasi-static equilibrium
///   m_p x_p'' + R_p x_p' + K_p x_p − f_x = 0
///   m_p y_p'' + (R_p+R_r) y_p' + (K_p+K_r) y_p − R_r y_r' − K_r y_r − f_y = −m_p g
///   m_r y_r'' + R_r (y_r' − y_p') + K_r (y_r − y_p) = −m_r g
///   θ_s' = 2π·f_shaft(t)
/// f = Σ_j K_b·max(δ_j, 0)^1.5·(cos φ_j, sin φ_j) is the force of the inner race on the outer
/// race, δ_j = (x_s − x_p) cos φ_j + (y_s − y_p) sin φ_j − c − Δδ_j,
/// φ_j = ((1 − r)/2)·θ_s + 2π j/n + slip_j (j = 0…n−1), r = d·cos α_eff / D.
/// F_u = unbalance m·e·Ω²·(cos θ_s, sin θ_s) + misalignment F_m·(cos 2θ_s, sin 2θ_s).
///
/// State (11): x_s, y_s, x_p, y_p, y_r, their velocities, θ_s. Starts at the static
/// equilibrium under the inputs at t = 0, at rest, θ_s = 0.
/// Inputs: "shaft_speed" [Hz], "radial_load" [N] (continuous, size 1).
/// Outputs: "acceleration" [m/s²], size 5: x_s'', y_s'', x_p'', y_p'', y_r'' (a slice of x'),
/// and the same one DoF at a time, size 1: "accel_shaft_x", "accel_shaft_y",
/// "accel_pedestal_x", "accel_pedestal_y", "accel_resonator_y" (indexed by SensorDof).
/// Roots: with a rectangular defect profile, the entry and exit edge of every ball (race
/// defect, 2n) or of the spall against each race (ball defect, 4).
class Bearing final : public Component {
 public:
  static constexpr int kNumDof = 5;
  static constexpr int kNumStates = 11;
  /// `slip_seed` draws the slip offsets; `max_cage_revolutions` bounds the cage angle of the
  /// run (the offset table repeats beyond it).
  Bearing(const TwinParameters& params, std::uint64_t slip_seed, double max_cage_revolutions);

  const InputPort& shaft_speed_input() const { return *shaft_speed_; }
  const InputPort& radial_load_input() const { return *radial_load_; }
  const OutputPort& acceleration_output() const { return *acceleration_; }
  const OutputPort& dof_acceleration_output(SensorDof dof) const {
    return *dof_acceleration_[static_cast<int>(dof)];
  }

  /// Angular span of the defect window on its race [rad] (0 without a race defect).
  double defect_span_rad() const { return span_rad_; }
  /// Extra deformation at the bottom of the defect [m].
  double defect_depth_m() const { return depth_m_; }
  /// For a ball defect: spans and depths against the outer and inner race.
  double ball_span_outer_rad() const { return ball_span_o_; }
  double ball_span_inner_rad() const { return ball_span_i_; }
  double ball_depth_outer_m() const { return ball_depth_o_; }
  double ball_depth_inner_m() const { return ball_depth_i_; }
  double ball_stiffness() const { return kb_; }
  /// Angle [rad] and contact load Q_j [N] of every ball (num_balls entries each) at state x,
  /// with slip and defect: the static load distribution when x is the initial state.
  void BallLoads(const double* x, double* angle_rad, double* load_n) const;
  double cage_ratio() const { return cage_ratio_; }  ///< (1 − r)/2: cage turns per shaft turn.
  double spin_ratio() const { return spin_ratio_; }  ///< (D/2d)(1 − r²): ball spins per turn.

  int num_continuous_states() const override { return kNumStates; }
  void CalcInitialState(const double* const* inputs, double* x0) const override;
  void CalcContinuous(double t, const double* x, const double* const* inputs,
                      double* const* outputs, double* xdot) const override;
  int num_roots() const override { return num_roots_; }
  void CalcRoots(double t, const double* x, const double* const* inputs, double* g) const override;

 private:
  // x' for the 10 mechanical states from (f, F, x). The hot path.
  void Accelerations(double shaft_speed_hz, double load_n, const double* x, double* xdot) const;
  double Profile(double s) const;  // Defect shape in [0, 1] for s in [0, 1).
  double SlipOffset(int ball, double cage_revolutions) const;
  // Calls visit(j, cos φ_j, sin φ_j, δ_j) for every ball at state x (defect and slip included).
  template <class Visit>
  void ForEachBall(const double* x, Visit&& visit) const;

  // Structure.
  const double ms_, ks_, rs_, mp_, kp_, rp_, mr_, kr_, rr_, g_;
  // Contact and kinematics.
  const int n_;
  const double kb_, clearance_, cage_ratio_, spin_ratio_;
  const double cos_step_, sin_step_;  // Rotation by the ball spacing 2π/n.
  // Defect.
  const DefectLocation location_;
  const DefectProfile profile_;
  const double ramp_;
  const double defect_angle_;
  const int defect_ball_;
  double span_rad_ = 0, depth_m_ = 0;
  double ball_span_o_ = 0, ball_span_i_ = 0, ball_depth_o_ = 0, ball_depth_i_ = 0;
  // Effects.
  const double unbalance_kg_m_, misalignment_n_, load_modulation_;
  const double slip_std_rad_;
  // Load path: the declared bearing load, the unit direction and Hertz part of the static
  // contact deflection under it, and the shaft supports' reference position (cached for it).
  const bool bearing_carries_load_;  // Else the seed's reading (K_s about the origin).
  const double nominal_load_n_;
  double contact_dir_x_ = 0, contact_dir_y_ = -1, contact_delta0_ = 0;
  double ref_x0_ = 0, ref_y0_ = 0;
  void SolveStaticContact();
  void ShaftReferenceAt(double load_n, double* rx, double* ry) const;
  void ShaftReference(double load_n, double* rx, double* ry) const;
  // Extended profile in units of the width: ball radius, strike point, exit length, depth.
  double ext_radius_ = 0, ext_strike_ = 0, ext_exit_len_ = 0, ext_depth_ = 0;
  std::vector<double> slip_table_;  // [revolution][ball], radians; fixed after construction.
  int slip_revolutions_ = 0;
  int num_roots_ = 0;

  const InputPort* shaft_speed_ = nullptr;
  const InputPort* radial_load_ = nullptr;
  const OutputPort* acceleration_ = nullptr;
  const OutputPort* dof_acceleration_[kNumDof] = {};
  // cos/sin at kTableSize equal steps of 2π, for an allocation- and libm-free sincos.
  static constexpr int kTableSize = 256;
  double cos_table_[kTableSize + 1] = {}, sin_table_[kTableSize + 1] = {};
  void SinCos(double angle, double* s, double* c) const;
};

}  // namespace bt::twin
