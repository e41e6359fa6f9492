#include "twin/framework/component.h"

#include "common/error.h"

namespace bt::twin {

const InputPort& Component::GetInputPort(const std::string& name) const {
  std::string known;
  for (const auto& p : inputs_) {
    if (p->name() == name) return *p;
    known += (known.empty() ? "" : ", ") + p->name();
  }
  throw ConfigError("component '" + name_ + "' has no input port '" + name + "' (inputs: " + known +
                    ")");
}

const OutputPort& Component::GetOutputPort(const std::string& name) const {
  std::string known;
  for (const auto& p : outputs_) {
    if (p->name() == name) return *p;
    known += (known.empty() ? "" : ", ") + p->name();
  }
  throw ConfigError("component '" + name_ + "' has no output port '" + name +
                    "' (outputs: " + known + ")");
}

const InputPort& Component::DeclareInputPort(const std::string& name, int size, PortRate rate) {
  BT_DEMAND(size > 0);
  inputs_.push_back(
      std::make_unique<InputPort>(this, num_input_ports(), PortSpec{name, size, rate}));
  return *inputs_.back();
}

const OutputPort& Component::DeclareOutputPort(const std::string& name, int size, PortRate rate) {
  BT_DEMAND(size > 0);
  outputs_.push_back(
      std::make_unique<OutputPort>(this, num_output_ports(), PortSpec{name, size, rate}, -1));
  return *outputs_.back();
}

const OutputPort& Component::DeclareDerivativeOutputPort(const std::string& name, int offset,
                                                         int size) {
  BT_DEMAND(size > 0 && offset >= 0);
  outputs_.push_back(std::make_unique<OutputPort>(
      this, num_output_ports(), PortSpec{name, size, PortRate::kContinuous}, offset));
  return *outputs_.back();
}

}  // namespace bt::twin
