// The continuous-time system interface shared by the fast and the reference integrator.
#pragma once

namespace bt::twin {

/// A continuous-time system x' = f(t, x). Implementations hold no mutable state, so one
/// instance may be integrated from several threads at once.
class OdeSystem {
 public:
  virtual ~OdeSystem() = default;
  virtual int num_states() const = 0;
  virtual void InitialState(double* x0) const = 0;
  virtual void Derivatives(double t, const double* x, double* xdot) const = 0;
  /// Event functions whose sign changes mark discontinuities (defect edges); the reference
  /// integrator locates them and restarts there. 0 for smooth systems.
  virtual int num_roots() const { return 0; }
  virtual void Roots(double /*t*/, const double* /*x*/, double* /*g*/) const {}
};

}  // namespace bt::twin
