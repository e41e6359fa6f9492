// Wiring of components into a diagram that the integrators can step.
//
//   DiagramBuilder builder;
//   auto& motor = builder.Add<MotorShaft>(profile);
//   auto& bearing = builder.Add<Bearing>(options);
//   builder.Connect(motor.shaft_speed_output(), bearing.shaft_speed_input());
//   std::unique_ptr<Diagram> diagram = builder.Build();   // every input connected, sizes match
#pragma once

#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "twin/framework/component.h"
#include "twin/ode_system.h"

namespace bt::twin {

/// The built system: the continuous components as one OdeSystem (states concatenated in the
/// order components were added), plus the sampled components run after integration.
class Diagram final : public OdeSystem {
 public:
  /// Limits of the allocation-free right-hand side (stack scratch).
  static constexpr int kMaxStates = 64;
  static constexpr int kMaxPortValues = 64;
  static constexpr int kMaxPortsPerComponent = 8;

  int num_states() const override { return num_states_; }
  void InitialState(double* x0) const override;
  void Derivatives(double t, const double* x, double* xdot) const override;
  int num_roots() const override { return num_roots_; }
  void Roots(double t, const double* x, double* g) const override;

  /// Offset of `component`'s first state in the diagram state vector.
  int state_offset(const Component& component) const;
  /// Value of continuous output `port` at (t, x), given x' = xdot there.
  void EvalContinuousOutput(const OutputPort& port, double t, const double* x, const double* xdot,
                            double* out) const;

  /// Continuous outputs that feed sampled inputs: the caller samples them at the internal rate
  /// (with EvalContinuousOutput) and passes them to RunSampled in this order.
  const std::vector<const OutputPort*>& recorded_ports() const { return recorded_ports_; }

  /// The streams of every sampled output, after RunSampled.
  class SampledResult {
   public:
    const Stream& at(const OutputPort& port) const;

   private:
    friend class Diagram;
    std::map<const OutputPort*, Stream> streams_;
  };
  SampledResult RunSampled(const SampledContext& context, std::vector<Stream> recorded) const;

 private:
  friend class DiagramBuilder;
  struct Source {  // Where a continuous input's value lives during a right-hand-side call.
    bool from_derivative = false;
    int offset = 0;  // Into xdot (derivative slice) or into the port-value scratch.
  };
  struct ContinuousEntry {
    const Component* component = nullptr;
    int state_offset = 0;
    int root_offset = 0;
    std::vector<Source> inputs;
    std::vector<int> output_offsets;  // -1 for derivative slices.
  };
  // Evaluates every continuous component; `scratch` receives the port values.
  void Evaluate(double t, const double* x, double* xdot, double* scratch) const;
  void GatherInputs(const ContinuousEntry& e, const double* xdot, const double* scratch,
                    const double** in) const;

  std::vector<std::unique_ptr<Component>> components_;
  std::vector<ContinuousEntry> continuous_;  // Topological order.
  std::vector<const Component*> sampled_;    // Topological order.
  std::map<const InputPort*, const OutputPort*> connections_;
  std::map<const OutputPort*, int> port_value_offset_;
  std::vector<const OutputPort*> recorded_ports_;
  std::map<const Component*, int> state_offsets_;
  int num_states_ = 0;
  int num_roots_ = 0;
};

class DiagramBuilder {
 public:
  DiagramBuilder() = default;
  DiagramBuilder(const DiagramBuilder&) = delete;
  DiagramBuilder& operator=(const DiagramBuilder&) = delete;

  /// Constructs a component owned by the builder (then by the diagram).
  template <class T, class... Args>
  T& Add(Args&&... args) {
    auto owned = std::make_unique<T>(std::forward<Args>(args)...);
    T& ref = *owned;
    components_.push_back(std::move(owned));
    return ref;
  }

  /// Throws ConfigError when a port belongs to no component of this builder, the sizes
  /// differ, a sampled output would feed a continuous input, or the input is already wired.
  void Connect(const OutputPort& from, const InputPort& to);

  /// Throws ConfigError naming the first unconnected input, or every component of an
  /// algebraic loop in order. The builder hands its components to the diagram: a second
  /// Build() throws ConfigError.
  std::unique_ptr<Diagram> Build();

 private:
  bool Owns(const Component& c) const;
  /// "'a' -> 'b' -> 'a'": the cycle among the components the topological sort could not place.
  std::string DescribeLoop(const std::vector<const Component*>& pending, bool sampled) const;
  bool built_ = false;
  std::vector<std::unique_ptr<Component>> components_;
  std::map<const InputPort*, const OutputPort*> connections_;
};

}  // namespace bt::twin
