// An independent test-signal generator for the update tests (issue 12, docs/update.md §5.1):
// the impulse model of a localized bearing fault after McFadden & Smith (1984) and Randall &
// Antoni (2011, MSSP 25, §2.2), written from those papers and sharing no code with src/twin.
//
//   x(t) = Σ_k A_k·h(t − t_k) + Σ_m s_m·cos(2π·m·f_r·t + φ_m) + Σ_h l_h·cos(2π·h·f_L·t + ψ_h)
//          + n(t)
//   t_k − t_{k−1} = T·(1 + σ·ε_k),  T = 1/f_fault,  ε_k ~ N(0, 1)  (slip: a random walk of phase)
//   A_k = A·(1 + m_L·cos(2π·f_r·t_k))                           (load-zone modulation at 1×)
//   h(t) = exp(−ζ·ω_n·t)·sin(ω_d·t), t >= 0                      (one structural resonance)
//
// Speed multiplies f_r, and with it every shaft order and the fault rate; slip only jitters the
// impulse times (it lowers and smears the fault lines, the shaft lines stay put); the line
// frequency f_L is fixed. Units are g.
#pragma once

#include <cstdint>
#include <vector>

namespace bt::testing {

struct ImpulseModel {
  double fs_hz = 12000.0;
  double duration_s = 2.0;
  std::uint64_t seed = 1;
  // Kinematics (a 6205 at 1797 rpm by default).
  double shaft_hz = 1797.0 / 60.0;
  int num_balls = 9;
  double ball_diameter_m = 7.94e-3;
  double pitch_diameter_m = 39.04e-3;
  double contact_angle_rad = 0.0;
  bool outer_race_fault = true;  ///< false: no impulses (a healthy bearing).
  // The impulse train.
  double impulse_g = 1.0;        ///< A: peak of each ringing impulse.
  double slip_fraction = 0.0;    ///< σ: std of each inter-impulse interval / T.
  double load_modulation = 0.0;  ///< m_L.
  double resonance_hz = 3500.0;  ///< ω_n / 2π.
  double damping_ratio = 0.05;   ///< ζ.
  // Shaft orders 1×, 2×, ... [g] and electrical lines at f_L, 2f_L, 3f_L [g].
  std::vector<double> shaft_orders_g = {0.02};
  double line_hz = 50.0;
  std::vector<double> line_harmonics_g;
  double noise_g = 0.05;  ///< Gaussian white noise std.

  /// The outer-race fault rate: BPFO = (n/2)·f_r·(1 − (d/D)·cos φ).
  double Bpfo() const;
  /// The signal, fs_hz·duration_s samples.
  std::vector<double> Generate() const;
};

}  // namespace bt::testing
