// Base class of twin components: declared ports, constant parameters, no mutable state.
//
// Continuous components (sources, the bearing) are evaluated inside the ODE right-hand side;
// their state lives in the integrator's state vector. Sampled components (noise, sensors) run
// once on whole streams after integration. Either way the component itself never changes, so
// one diagram can be simulated many times, or from several threads.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "twin/framework/port.h"

namespace bt::twin {

/// A stream of samples of one port: `size` values per sample, interleaved.
struct Stream {
  double rate_hz = 0;
  int size = 1;
  std::vector<double> values;
  long num_samples() const { return size > 0 ? static_cast<long>(values.size()) / size : 0; }
};

/// What sampled components know about the run.
struct SampledContext {
  double output_rate_hz = 0;    ///< fs.
  double internal_rate_hz = 0;  ///< fs · decimation, the rate continuous ports are sampled at.
  int decimation = 1;
  long num_output_samples = 0;
  std::uint64_t seed = 0;
};

class Component {
 public:
  explicit Component(std::string name) : name_(std::move(name)) {}
  virtual ~Component() = default;
  Component(const Component&) = delete;
  Component& operator=(const Component&) = delete;

  const std::string& name() const { return name_; }
  int num_input_ports() const { return static_cast<int>(inputs_.size()); }
  int num_output_ports() const { return static_cast<int>(outputs_.size()); }
  const InputPort& input_port(int i) const { return *inputs_.at(i); }
  const OutputPort& output_port(int i) const { return *outputs_.at(i); }
  /// Throws ConfigError listing this component's ports when `name` is not one of them.
  const InputPort& GetInputPort(const std::string& name) const;
  const OutputPort& GetOutputPort(const std::string& name) const;

  bool is_sampled() const { return sampled_; }

  // --- Continuous components --------------------------------------------------------------
  virtual int num_continuous_states() const { return 0; }
  /// Initial state; `inputs[i]` holds continuous input i at t = 0.
  virtual void CalcInitialState(const double* const* /*inputs*/, double* /*x0*/) const {}
  /// Computes the outputs that are not derivative slices and, for stateful components, x'.
  /// `outputs[i]` is null for derivative-slice outputs.
  virtual void CalcContinuous(double /*t*/, const double* /*x*/, const double* const* /*inputs*/,
                              double* const* /*outputs*/, double* /*xdot*/) const {}
  virtual int num_roots() const { return 0; }
  virtual void CalcRoots(double /*t*/, const double* /*x*/, const double* const* /*inputs*/,
                         double* /*g*/) const {}

  // --- Sampled components -----------------------------------------------------------------
  /// Produces every output stream from the input streams (continuous inputs at the internal
  /// rate, sampled inputs at fs).
  virtual void CalcSampled(const SampledContext& /*context*/,
                           const std::vector<const Stream*>& /*inputs*/,
                           std::vector<Stream>* /*outputs*/) const {}

 protected:
  void set_sampled(bool sampled) { sampled_ = sampled; }
  const InputPort& DeclareInputPort(const std::string& name, int size, PortRate rate);
  const OutputPort& DeclareOutputPort(const std::string& name, int size, PortRate rate);
  /// An output equal to x'[offset, offset + size) of this component's own states.
  const OutputPort& DeclareDerivativeOutputPort(const std::string& name, int offset, int size);

 private:
  std::string name_;
  bool sampled_ = false;
  std::vector<std::unique_ptr<InputPort>> inputs_;
  std::vector<std::unique_ptr<OutputPort>> outputs_;
};

}  // namespace bt::twin
