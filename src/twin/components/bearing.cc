#include "twin/components/bearing.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "common/error.h"
#include "twin/internal/dsp.h"

namespace bt::twin {
namespace {

constexpr double kTwoPi = 2 * std::numbers::pi;

// Depth a ball of diameter `diameter` drops into a gap of width `width` (chord sagitta).
double Sagitta(double diameter, double width) {
  const double r = 0.5 * diameter, b = 0.5 * std::min(width, diameter);
  return r - std::sqrt(r * r - b * b);
}

double EffectiveR(const TwinParameters& p) {
  const auto& g = p.geometry;
  return g.ball_diameter_m * std::cos(g.contact_angle_rad + p.effects.contact_angle_shift_rad) /
         g.pitch_diameter_m;
}

}  // namespace

Bearing::Bearing(const TwinParameters& p, std::uint64_t slip_seed, double max_cage_revolutions)
    : Component("bearing"),
      ms_((p.Validate(), p.structure.shaft_mass_kg)),
      ks_(p.structure.shaft_stiffness_n_per_m),
      rs_(p.structure.shaft_damping_n_s_per_m),
      mp_(p.structure.pedestal_mass_kg),
      kp_(p.structure.pedestal_stiffness_n_per_m),
      rp_(p.structure.pedestal_damping_n_s_per_m),
      mr_(p.structure.resonator_mass_kg),
      kr_(p.structure.resonator_stiffness_n_per_m()),
      rr_(p.structure.resonator_damping_n_s_per_m()),
      g_(p.structure.gravity_m_per_s2),
      n_(p.geometry.num_balls),
      kb_(EffectiveBallStiffness(p)),
      clearance_(p.contact.radial_clearance_m),
      cage_ratio_(0.5 * (1 - EffectiveR(p))),
      spin_ratio_(p.geometry.pitch_diameter_m / (2 * p.geometry.ball_diameter_m) *
                  (1 - EffectiveR(p) * EffectiveR(p))),
      cos_step_(std::cos(kTwoPi / p.geometry.num_balls)),
      sin_step_(std::sin(kTwoPi / p.geometry.num_balls)),
      location_(p.defect.location),
      profile_(p.defect.profile),
      ramp_(p.defect.ramp_fraction),
      defect_angle_(p.defect.angle_rad),
      defect_ball_(p.defect.ball_index),
      unbalance_kg_m_(p.effects.unbalance_kg_m),
      misalignment_n_(p.effects.misalignment_force_n),
      load_modulation_(p.effects.load_modulation_index),
      slip_std_rad_(p.effects.slip_std_fraction * kTwoPi / p.geometry.num_balls),
      bearing_carries_load_(p.operating.bearing_carries_load),
      nominal_load_n_(p.operating.radial_load_n) {
  if (!(max_cage_revolutions >= 0) || !std::isfinite(max_cage_revolutions)) {
    std::ostringstream os;
    os << "Bearing: max_cage_revolutions = " << max_cage_revolutions << "; must be >= 0";
    throw ConfigError(os.str());
  }
  const double d = p.geometry.ball_diameter_m, dp = p.geometry.pitch_diameter_m;
  const double w = p.defect.width_m, h = p.defect.depth_m;
  // Each race's own contact diameter: D + d (outer), D − d (inner). The seed paper uses the
  // outer form for both, which understates the inner span (docs/model.md).
  switch (location_) {
    case DefectLocation::kNone:
      break;
    case DefectLocation::kOuterRace:
      span_rad_ = 2 * std::asin(std::min(1.0, w / (dp + d)));
      depth_m_ = std::min(h, Sagitta(d, w));
      break;
    case DefectLocation::kInnerRace:
      span_rad_ = 2 * std::asin(std::min(1.0, w / (dp - d)));
      depth_m_ = std::min(h, Sagitta(d, w));
      break;
    case DefectLocation::kBall: {
      // [Fan2025] §3.1, Eqs. (8)–(9): the spall's angular width on the ball, mapped onto each
      // race; depth of the ball's flat against the outer (concave) and inner (convex) race, as
      // in the Modelica bench code [RuanBenchCode] (docs/references.md).
      const double dphi_b = 2 * std::asin(std::min(1.0, w / d));
      const double d_o = dp + d, d_i = dp - d;
      ball_span_o_ = dphi_b * d / d_o;
      ball_span_i_ = dphi_b * d / d_i;
      const double cdr = Sagitta(d, w), cdo = Sagitta(d_o, w), cdi = Sagitta(d_i, w);
      ball_depth_o_ = std::min(h, cdr - cdo);
      ball_depth_i_ = std::min(h, cdr + cdi);
      break;
    }
  }
  if (profile_ == DefectProfile::kExtended &&
      (location_ == DefectLocation::kOuterRace || location_ == DefectLocation::kInnerRace) &&
      depth_m_ > 0) {
    // docs/model.md "Extended defects": in units of the width B, the ball's centre follows the
    // entry edge's arc z = r − sqrt(r² − u²) down to the felt depth z_m (reached at u_m), and
    // strikes the exit edge at u_c = B − u_m, where it is re-stressed along the tangent of the
    // exit arc at the strike point (slope u_m/(r − z_m)), i.e. over L_e = z_m·(r − z_m)/u_m.
    const double r = 0.5 * d, zm = depth_m_;
    const double um = std::sqrt(zm * (2 * r - zm));
    ext_radius_ = r / w;
    ext_strike_ = (w - um) / w;
    ext_exit_len_ = zm * (r - zm) / um / w;
    ext_depth_ = zm / w;
  }
  if (profile_ == DefectProfile::kRectangular) {
    if (location_ == DefectLocation::kOuterRace || location_ == DefectLocation::kInnerRace) {
      num_roots_ = 2 * n_;
    } else if (location_ == DefectLocation::kBall) {
      num_roots_ = 4;
    }
  }
  if (slip_std_rad_ > 0) {
    // A fresh offset per ball per cage revolution; +2 so that the blend at the last
    // revolution has a successor.
    slip_revolutions_ = static_cast<int>(std::ceil(max_cage_revolutions)) + 2;
    slip_table_.resize(static_cast<std::size_t>(slip_revolutions_) * n_);
    internal::GaussianSource gauss(slip_seed);
    for (double& v : slip_table_) v = slip_std_rad_ * gauss.Next();
  }
  SolveStaticContact();
  shaft_speed_ = &DeclareInputPort("shaft_speed", 1, PortRate::kContinuous);
  radial_load_ = &DeclareInputPort("radial_load", 1, PortRate::kContinuous);
  acceleration_ = &DeclareDerivativeOutputPort("acceleration", kNumDof, kNumDof);
  const char* names[kNumDof] = {"accel_shaft_x", "accel_shaft_y", "accel_pedestal_x",
                                "accel_pedestal_y", "accel_resonator_y"};
  for (int i = 0; i < kNumDof; ++i) {
    dof_acceleration_[i] = &DeclareDerivativeOutputPort(names[i], kNumDof + i, 1);
  }
  for (int i = 0; i <= kTableSize; ++i) {
    cos_table_[i] = std::cos(kTwoPi * i / kTableSize);
    sin_table_[i] = std::sin(kTwoPi * i / kTableSize);
  }
}

void Bearing::SinCos(double angle, double* s, double* c) const {
  // Table point plus a remainder below 2π/256 = 0.0245 rad, whose sin/cos series are
  // accurate to 1e-13: several times cheaper than libm's sincos in the hot path.
  const double turns = angle * (kTableSize / kTwoPi);
  const double k = std::floor(turns);
  const double r = (turns - k) * (kTwoPi / kTableSize);
  const long i = static_cast<long>(k) & (kTableSize - 1);
  const double r2 = r * r;
  const double cr = 1 - r2 * (0.5 - r2 * (1.0 / 24 - r2 / 720));
  const double sr = r * (1 - r2 * (1.0 / 6 - r2 * (1.0 / 120 - r2 / 5040)));
  *c = cos_table_[i] * cr - sin_table_[i] * sr;
  *s = sin_table_[i] * cr + cos_table_[i] * sr;
}

double Bearing::Profile(double s) const {
  if (profile_ == DefectProfile::kRectangular) return 1.0;
  if (ext_depth_ > 0) {  // Extended race defect, in units of the width (constructor).
    if (s >= ext_strike_) {
      const double rise = (s - ext_strike_) / ext_exit_len_;
      return rise >= 1 ? 0.0 : 1 - rise;
    }
    if (s >= ext_radius_) return 1.0;
    const double z = ext_radius_ - std::sqrt(ext_radius_ * ext_radius_ - s * s);
    return std::min(1.0, z / ext_depth_);
  }
  if (s < ramp_) return 0.5 - 0.5 * std::cos(std::numbers::pi * s / ramp_);
  if (s > 1 - ramp_) return 0.5 - 0.5 * std::cos(std::numbers::pi * (1 - s) / ramp_);
  return 1.0;
}

double Bearing::SlipOffset(int ball, double cage_revolutions) const {
  const double q = std::max(0.0, cage_revolutions);
  const double k = std::floor(q);
  const double u = q - k;
  const double w = u * u * (3 - 2 * u);  // C¹ blend from one revolution's offset to the next.
  const long i0 = static_cast<long>(k) % slip_revolutions_;
  const long i1 = (i0 + 1) % slip_revolutions_;
  return (1 - w) * slip_table_[i0 * n_ + ball] + w * slip_table_[i1 * n_ + ball];
}

template <class Visit>
void Bearing::ForEachBall(const double* x, Visit&& visit) const {
  const double dx = x[0] - x[2], dy = x[1] - x[3];
  const double theta = x[10];

  // Angle of ball 0; the others follow by rotating with the precomputed ball spacing, so the
  // per-ball loop has no trigonometric calls.
  const double cage = cage_ratio_ * theta;
  double c, s;
  SinCos(cage, &s, &c);

  // Angle of ball 0 past the leading edge of a race defect, in [0, 2π).
  const bool race_defect =
      location_ == DefectLocation::kOuterRace || location_ == DefectLocation::kInnerRace;
  double rel0 = 0;
  if (race_defect) {
    double lead = defect_angle_ - 0.5 * span_rad_;
    if (location_ == DefectLocation::kInnerRace) lead += theta;
    rel0 = cage - lead;
    rel0 -= kTwoPi * std::floor(rel0 / kTwoPi);
  }
  const double step = kTwoPi / n_;
  const double cage_revs = cage / kTwoPi;
  const bool slip = slip_std_rad_ > 0;

  for (int j = 0; j < n_; ++j) {
    double cj = c, sj = s;
    double rel = rel0 + j * step;
    if (slip) {
      const double e = SlipOffset(j, cage_revs);
      // cos/sin of the small offset by series (|e| ≲ 0.1 rad: error < 1e-10).
      const double e2 = e * e;
      const double ce = 1 - e2 * (0.5 - e2 * (1.0 / 24 - e2 / 720));
      const double se = e * (1 - e2 * (1.0 / 6 - e2 * (1.0 / 120 - e2 / 5040)));
      cj = c * ce - s * se;
      sj = s * ce + c * se;
      rel += e;
    }
    double delta = dx * cj + dy * sj - clearance_;
    if (race_defect) {
      if (rel >= kTwoPi) rel -= kTwoPi;
      if (rel < 0) rel += kTwoPi;
      if (rel < span_rad_) delta -= depth_m_ * Profile(rel / span_rad_);
    } else if (location_ == DefectLocation::kBall && j == defect_ball_) {
      double psi = spin_ratio_ * theta + defect_angle_;
      psi -= kTwoPi * std::floor(psi / kTwoPi);
      if (psi < ball_span_o_) {
        delta -= ball_depth_o_ * Profile(psi / ball_span_o_);
      } else if (psi >= std::numbers::pi && psi < std::numbers::pi + ball_span_i_) {
        delta -= ball_depth_i_ * Profile((psi - std::numbers::pi) / ball_span_i_);
      }
    }
    visit(j, cj, sj, delta);
    const double cn = c * cos_step_ - s * sin_step_;
    s = s * cos_step_ + c * sin_step_;
    c = cn;
  }
}

void Bearing::BallLoads(const double* x, double* angle_rad, double* load_n) const {
  ForEachBall(x, [&](int j, double cj, double sj, double delta) {
    angle_rad[j] = std::atan2(sj, cj);
    load_n[j] = delta > 0 ? kb_ * delta * std::sqrt(delta) : 0.0;
  });
}

void Bearing::Accelerations(double shaft_speed_hz, double load_n, const double* x,
                            double* xdot) const {
  const double xs = x[0], ys = x[1], xp = x[2], yp = x[3], yr = x[4];
  const double vxs = x[5], vys = x[6], vxp = x[7], vyp = x[8], vyr = x[9];
  const double theta = x[10];
  double fx = 0, fy = 0;
  ForEachBall(x, [&](int, double cj, double sj, double delta) {
    if (delta > 0) {
      const double q = kb_ * delta * std::sqrt(delta);
      fx += q * cj;
      fy += q * sj;
    }
  });

  // The load carried by the bearing at this instant; the shaft supports act about the shaft's
  // quasi-static position under it (docs/model.md "Load path").
  double load = load_n;
  double ext_x = 0, ext_y = -ms_ * g_;
  if (unbalance_kg_m_ != 0 || misalignment_n_ != 0 || load_modulation_ != 0) {
    double ct, st;
    SinCos(theta, &st, &ct);
    const double omega = kTwoPi * shaft_speed_hz;
    const double fu = unbalance_kg_m_ * omega * omega;
    const double c2 = ct * ct - st * st, s2 = 2 * st * ct;
    ext_x += fu * ct + misalignment_n_ * c2;
    ext_y += fu * st + misalignment_n_ * s2;
    load *= 1 + load_modulation_ * ct;
  }
  ext_y -= load;
  double ref_x, ref_y;
  ShaftReference(load, &ref_x, &ref_y);

  xdot[0] = vxs;
  xdot[1] = vys;
  xdot[2] = vxp;
  xdot[3] = vyp;
  xdot[4] = vyr;
  const double inv_ms = 1 / ms_, inv_mp = 1 / mp_, inv_mr = 1 / mr_;
  xdot[5] = (-rs_ * vxs - ks_ * (xs - ref_x) - fx + ext_x) * inv_ms;
  xdot[6] = (-rs_ * vys - ks_ * (ys - ref_y) - fy + ext_y) * inv_ms;
  xdot[7] = (-rp_ * vxp - kp_ * xp + fx) * inv_mp;
  xdot[8] = (-(rp_ + rr_) * vyp - (kp_ + kr_) * yp + rr_ * vyr + kr_ * yr + fy) * inv_mp - g_;
  xdot[9] = (-rr_ * (vyr - vyp) - kr_ * (yr - yp)) * inv_mr - g_;
  xdot[10] = kTwoPi * shaft_speed_hz;
}

void Bearing::SolveStaticContact() {
  // Relative displacement d = (x_s − x_p, y_s − y_p) at which the balls, at θ_s = 0 without
  // slip or defect, push the outer race with f = (0, −F0): Newton on two unknowns with the
  // analytic Jacobian Σ 1.5·K_b·δ^0.5·e eᵀ.
  const double f0 = nominal_load_n_;
  double dx = 0, dy = -clearance_;
  if (f0 > 0) {
    dy -= std::cbrt(std::pow(4.37 * f0 / (n_ * kb_), 2.0));  // Stribeck's most loaded ball.
    auto eval = [&](double ex, double ey, Eigen::Vector2d* g, Eigen::Matrix2d* jac) {
      *g = Eigen::Vector2d(0, f0);
      jac->setZero();
      for (int j = 0; j < n_; ++j) {
        const double phi = kTwoPi * j / n_;
        const Eigen::Vector2d e(std::cos(phi), std::sin(phi));
        const double delta = ex * e[0] + ey * e[1] - clearance_;
        if (delta <= 0) continue;
        *g += kb_ * delta * std::sqrt(delta) * e;
        *jac += 1.5 * kb_ * std::sqrt(delta) * e * e.transpose();
      }
    };
    Eigen::Vector2d g;
    Eigen::Matrix2d jac;
    eval(dx, dy, &g, &jac);
    for (int iter = 0; iter < 100 && g.norm() > 1e-12 * f0; ++iter) {
      // A small diagonal term keeps the step defined while only one ball is loaded.
      const Eigen::Vector2d step =
          (jac + 1e-9 * jac.trace() * Eigen::Matrix2d::Identity()).fullPivLu().solve(-g);
      double alpha = 1;
      for (int ls = 0; ls < 40; ++ls, alpha *= 0.5) {
        Eigen::Vector2d gt;
        Eigen::Matrix2d jt;
        eval(dx + alpha * step[0], dy + alpha * step[1], &gt, &jt);
        if (gt.norm() < g.norm()) {
          dx += alpha * step[0];
          dy += alpha * step[1];
          g = gt;
          jac = jt;
          break;
        }
      }
    }
    if (!(g.norm() <= 1e-6 * f0)) {
      std::ostringstream os;
      os << "Bearing: no static contact equilibrium for radial_load_n = " << f0
         << " (force residual " << g.norm() << " N)";
      throw SolverError(os.str());
    }
  }
  const double norm = std::hypot(dx, dy);
  contact_dir_x_ = norm > 0 ? dx / norm : 0;
  contact_dir_y_ = norm > 0 ? dy / norm : -1;
  contact_delta0_ = std::max(0.0, norm - clearance_);
  ShaftReferenceAt(f0, &ref_x0_, &ref_y0_);
}

void Bearing::ShaftReferenceAt(double load_n, double* rx, double* ry) const {
  // Quasi-static state under the bearing load F: the pedestal carries F and the weights above
  // it, the contact deflection scales as F^(2/3) (exact for zero clearance), and the shaft
  // supports carry only the shaft's weight.
  const double f0 = nominal_load_n_;
  const double scale = f0 > 0 ? std::cbrt((load_n / f0) * (load_n / f0)) : 0.0;
  const double reach = clearance_ + contact_delta0_ * scale;
  const double yp = -(load_n + (mp_ + mr_) * g_) / kp_;
  *rx = contact_dir_x_ * reach;
  *ry = yp + contact_dir_y_ * reach + ms_ * g_ / ks_;
}

void Bearing::ShaftReference(double load_n, double* rx, double* ry) const {
  if (!bearing_carries_load_) {  // The seed's reading: K_s about the origin.
    *rx = 0;
    *ry = 0;
    return;
  }
  if (load_n == nominal_load_n_) {
    *rx = ref_x0_;
    *ry = ref_y0_;
    return;
  }
  ShaftReferenceAt(load_n, rx, ry);
}

void Bearing::CalcContinuous(double /*t*/, const double* x, const double* const* inputs,
                             double* const* /*outputs*/, double* xdot) const {
  Accelerations(inputs[0][0], inputs[1][0], x, xdot);
}

void Bearing::CalcInitialState(const double* const* inputs, double* x0) const {
  const double f = inputs[0][0], load = inputs[1][0];
  // Starting guess: the quasi-static state under the load (ideal ball set, θ_s = 0), where the
  // shaft supports are relaxed; then Newton on the five static force balances (velocities
  // zero), which adds the slip offsets and a ball that starts in the defect.
  std::fill(x0, x0 + kNumStates, 0.0);
  const double w = load + ms_ * g_;
  if (bearing_carries_load_) {
    double rx, ry;
    ShaftReferenceAt(load, &rx, &ry);
    x0[0] = rx;
    x0[1] = ry - ms_ * g_ / ks_;
    x0[3] = -(load + (mp_ + mr_) * g_) / kp_;
  } else {
    // The seed's reading: the contact carries the shaft's weight and the load with the
    // Stribeck ball load 5W/n, both supports in parallel.
    const double delta0 = std::cbrt(std::pow(std::max(5 * w / n_, 1e-6) / kb_, 2.0));
    x0[3] = -(w + (mp_ + mr_) * g_) / (ks_ + kp_);
    x0[1] = x0[3] - delta0 - clearance_;
  }
  x0[4] = x0[3] - mr_ * g_ / kr_;
  const double masses[kNumDof] = {ms_, ms_, mp_, mp_, mr_};
  auto residual = [&](const double* x) {
    double xd[kNumStates];
    Accelerations(f, load, x, xd);
    Eigen::Matrix<double, kNumDof, 1> r;
    for (int i = 0; i < kNumDof; ++i) r[i] = masses[i] * xd[kNumDof + i];  // Forces [N].
    return r;
  };
  const double force_tol = 1e-9 * (w + (ms_ + mp_ + mr_) * g_);
  Eigen::Matrix<double, kNumDof, 1> r = residual(x0);
  for (int iter = 0; iter < 100 && r.norm() > force_tol; ++iter) {
    Eigen::Matrix<double, kNumDof, kNumDof> jac;
    for (int k = 0; k < kNumDof; ++k) {
      double xp[kNumStates];
      std::copy(x0, x0 + kNumStates, xp);
      const double hstep = 1e-9 + 1e-7 * std::abs(x0[k]);
      xp[k] += hstep;
      jac.col(k) = (residual(xp) - r) / hstep;
    }
    const Eigen::Matrix<double, kNumDof, 1> dq = jac.fullPivLu().solve(-r);
    // Backtracking keeps Newton from overshooting into the no-contact region.
    double alpha = 1;
    for (int ls = 0; ls < 30; ++ls, alpha *= 0.5) {
      double xt[kNumStates];
      std::copy(x0, x0 + kNumStates, xt);
      for (int k = 0; k < kNumDof; ++k) xt[k] += alpha * dq[k];
      const auto rt = residual(xt);
      if (rt.norm() < r.norm()) {
        std::copy(xt, xt + kNumStates, x0);
        r = rt;
        break;
      }
    }
  }
  if (!(r.norm() <= 1e3 * force_tol)) {
    std::ostringstream os;
    os << "Bearing: no static equilibrium found (force residual " << r.norm() << " N)";
    throw SolverError(os.str());
  }
}

void Bearing::CalcRoots(double /*t*/, const double* x, const double* const* /*inputs*/,
                        double* g) const {
  // sin(A/2) of an unwrapped angle A changes sign exactly when A crosses a multiple of 2π,
  // and is continuous in time, as root finding needs.
  const double theta = x[10];
  const double cage = cage_ratio_ * theta;
  if (location_ == DefectLocation::kBall) {
    const double psi = spin_ratio_ * theta + defect_angle_;
    g[0] = std::sin(0.5 * psi);
    g[1] = std::sin(0.5 * (psi - ball_span_o_));
    g[2] = std::sin(0.5 * (psi - std::numbers::pi));
    g[3] = std::sin(0.5 * (psi - std::numbers::pi - ball_span_i_));
    return;
  }
  double lead = defect_angle_ - 0.5 * span_rad_;
  if (location_ == DefectLocation::kInnerRace) lead += theta;
  for (int j = 0; j < n_; ++j) {
    double a = cage + j * kTwoPi / n_ - lead;
    if (slip_std_rad_ > 0) a += SlipOffset(j, cage / kTwoPi);
    g[2 * j] = std::sin(0.5 * a);
    g[2 * j + 1] = std::sin(0.5 * (a - span_rad_));
  }
}

}  // namespace bt::twin
