#include "twin/framework/diagram_builder.h"

#include <algorithm>
#include <cstring>
#include <set>

#include "common/error.h"

namespace bt::twin {
namespace {

std::string PortName(const InputPort& p) { return p.owner().name() + "." + p.name(); }
std::string PortName(const OutputPort& p) { return p.owner().name() + "." + p.name(); }

}  // namespace

// ---------------------------------------------------------------------------------------------
// DiagramBuilder

std::string DiagramBuilder::DescribeLoop(const std::vector<const Component*>& pending,
                                         bool sampled) const {
  // Every pending component waits on another pending one (of its own kind, or on itself through
  // a non-derivative output), so following "waits on" from any of them must revisit one: the
  // revisited stretch is the cycle.
  auto waits_on = [&](const Component* c) -> const Component* {
    for (int i = 0; i < c->num_input_ports(); ++i) {
      const OutputPort* src = connections_.at(&c->input_port(i));
      const Component* owner = &src->owner();
      if (owner == c && src->derivative_offset() < 0) return c;
      if (owner != c && owner->is_sampled() == sampled &&
          std::find(pending.begin(), pending.end(), owner) != pending.end()) {
        return owner;
      }
    }
    return nullptr;
  };
  std::vector<const Component*> path;
  const Component* c = pending.front();
  while (c != nullptr && std::find(path.begin(), path.end(), c) == path.end()) {
    path.push_back(c);
    c = waits_on(c);
  }
  BT_DEMAND(c != nullptr);
  // "Waits on" runs against the data flow: print the cycle reversed, in wiring order.
  std::vector<const Component*> cycle(std::find(path.begin(), path.end(), c), path.end());
  std::reverse(cycle.begin(), cycle.end());
  std::string text;
  for (const Component* member : cycle) text += "'" + member->name() + "' -> ";
  return text + "'" + cycle.front()->name() + "'";
}

bool DiagramBuilder::Owns(const Component& c) const {
  return std::any_of(components_.begin(), components_.end(),
                     [&](const auto& p) { return p.get() == &c; });
}

void DiagramBuilder::Connect(const OutputPort& from, const InputPort& to) {
  if (!Owns(from.owner()) || !Owns(to.owner())) {
    throw ConfigError("Connect(" + PortName(from) + " -> " + PortName(to) +
                      "): both components must have been added to this builder");
  }
  if (from.size() != to.size()) {
    throw ConfigError("Connect(" + PortName(from) + " -> " + PortName(to) + "): size " +
                      std::to_string(from.size()) + " != " + std::to_string(to.size()));
  }
  if (from.rate() == PortRate::kSampled && to.rate() == PortRate::kContinuous) {
    throw ConfigError("Connect(" + PortName(from) + " -> " + PortName(to) +
                      "): a sampled output cannot feed a continuous input");
  }
  if (connections_.count(&to)) {
    throw ConfigError("Connect(" + PortName(from) + " -> " + PortName(to) + "): input " +
                      PortName(to) + " is already connected to " + PortName(*connections_[&to]));
  }
  connections_[&to] = &from;
}

std::unique_ptr<Diagram> DiagramBuilder::Build() {
  // The first Build() hands the components to its diagram; a second one would silently return
  // an empty diagram that integrates nothing.
  if (built_) {
    throw ConfigError(
        "DiagramBuilder::Build: called twice; the first diagram owns the "
        "components (use a new builder for a second diagram)");
  }
  for (const auto& c : components_) {
    for (int i = 0; i < c->num_input_ports(); ++i) {
      if (!connections_.count(&c->input_port(i))) {
        throw ConfigError("DiagramBuilder::Build: input " + PortName(c->input_port(i)) +
                          " is not connected");
      }
    }
    if (c->num_input_ports() > Diagram::kMaxPortsPerComponent ||
        c->num_output_ports() > Diagram::kMaxPortsPerComponent) {
      throw ConfigError("DiagramBuilder::Build: component '" + c->name() + "' has more than " +
                        std::to_string(Diagram::kMaxPortsPerComponent) + " ports on one side");
    }
  }
  auto d = std::unique_ptr<Diagram>(new Diagram());
  d->connections_ = connections_;

  // States in the order components were added.
  for (const auto& c : components_) {
    if (c->is_sampled()) continue;
    d->state_offsets_[c.get()] = d->num_states_;
    d->num_states_ += c->num_continuous_states();
  }
  if (d->num_states_ > Diagram::kMaxStates) {
    throw ConfigError("DiagramBuilder::Build: " + std::to_string(d->num_states_) +
                      " states; at most " + std::to_string(Diagram::kMaxStates));
  }

  // Topological order (Kahn) separately for the continuous and the sampled components.
  auto order = [&](bool sampled) {
    std::vector<const Component*> result;
    std::set<const Component*> done;
    std::vector<const Component*> pending;
    for (const auto& c : components_) {
      if (c->is_sampled() == sampled) pending.push_back(c.get());
    }
    while (!pending.empty()) {
      bool progressed = false;
      for (auto it = pending.begin(); it != pending.end();) {
        const Component* c = *it;
        bool ready = true;
        for (int i = 0; i < c->num_input_ports(); ++i) {
          const OutputPort* src = connections_.at(&c->input_port(i));
          const Component* owner = &src->owner();
          // Derivative slices of a continuous component are ready once it has run; other
          // producers of the same kind must run first.
          if (owner->is_sampled() == sampled && owner != c && !done.count(owner)) ready = false;
          if (owner == c && src->derivative_offset() < 0) ready = false;
        }
        if (ready) {
          result.push_back(c);
          done.insert(c);
          it = pending.erase(it);
          progressed = true;
        } else {
          ++it;
        }
      }
      if (!progressed) {
        throw ConfigError("DiagramBuilder::Build: algebraic loop " +
                          DescribeLoop(pending, sampled));
      }
    }
    return result;
  };

  int scratch = 0;
  for (const Component* c : order(false)) {
    Diagram::ContinuousEntry e;
    e.component = c;
    e.state_offset = d->state_offsets_.at(c);
    e.root_offset = d->num_roots_;
    d->num_roots_ += c->num_roots();
    for (int i = 0; i < c->num_output_ports(); ++i) {
      const OutputPort& p = c->output_port(i);
      if (p.derivative_offset() >= 0) {
        BT_DEMAND(p.derivative_offset() + p.size() <= c->num_continuous_states());
        e.output_offsets.push_back(-1);
      } else {
        e.output_offsets.push_back(scratch);
        d->port_value_offset_[&p] = scratch;
        scratch += p.size();
      }
    }
    d->continuous_.push_back(std::move(e));
  }
  if (scratch > Diagram::kMaxPortValues) {
    throw ConfigError("DiagramBuilder::Build: " + std::to_string(scratch) +
                      " continuous port values; at most " +
                      std::to_string(Diagram::kMaxPortValues));
  }
  for (auto& e : d->continuous_) {
    for (int i = 0; i < e.component->num_input_ports(); ++i) {
      const OutputPort* src = connections_.at(&e.component->input_port(i));
      Diagram::Source s;
      if (src->derivative_offset() >= 0) {
        s.from_derivative = true;
        s.offset = d->state_offsets_.at(&src->owner()) + src->derivative_offset();
      } else {
        s.offset = d->port_value_offset_.at(src);
      }
      e.inputs.push_back(s);
    }
  }
  d->sampled_ = order(true);
  for (const Component* c : d->sampled_) {
    for (int i = 0; i < c->num_input_ports(); ++i) {
      const OutputPort* src = connections_.at(&c->input_port(i));
      if (src->rate() == PortRate::kContinuous &&
          std::find(d->recorded_ports_.begin(), d->recorded_ports_.end(), src) ==
              d->recorded_ports_.end()) {
        d->recorded_ports_.push_back(src);
      }
    }
  }
  d->components_ = std::move(components_);
  components_.clear();
  connections_.clear();
  built_ = true;
  return d;
}

// ---------------------------------------------------------------------------------------------
// Diagram

int Diagram::state_offset(const Component& component) const {
  auto it = state_offsets_.find(&component);
  if (it == state_offsets_.end()) {
    throw ConfigError("Diagram::state_offset: '" + component.name() +
                      "' is not a continuous component of this diagram");
  }
  return it->second;
}

void Diagram::GatherInputs(const ContinuousEntry& e, const double* xdot, const double* scratch,
                           const double** in) const {
  for (std::size_t i = 0; i < e.inputs.size(); ++i) {
    in[i] = e.inputs[i].from_derivative ? xdot + e.inputs[i].offset : scratch + e.inputs[i].offset;
  }
}

void Diagram::Evaluate(double t, const double* x, double* xdot, double* scratch) const {
  const double* in[kMaxPortsPerComponent];
  double* out[kMaxPortsPerComponent];
  for (const ContinuousEntry& e : continuous_) {
    GatherInputs(e, xdot, scratch, in);
    for (std::size_t i = 0; i < e.output_offsets.size(); ++i) {
      out[i] = e.output_offsets[i] >= 0 ? scratch + e.output_offsets[i] : nullptr;
    }
    e.component->CalcContinuous(t, x + e.state_offset, in, out, xdot + e.state_offset);
  }
}

void Diagram::Derivatives(double t, const double* x, double* xdot) const {
  double scratch[kMaxPortValues];
  Evaluate(t, x, xdot, scratch);
}

void Diagram::InitialState(double* x0) const {
  // Stateless sources are evaluated at t = 0 first so stateful components can start in
  // equilibrium with their inputs. x' is not yet known: derivative-slice inputs read zeros.
  double scratch[kMaxPortValues] = {};
  double xdot[kMaxStates] = {};
  double xtmp[kMaxStates] = {};
  const double* in[kMaxPortsPerComponent];
  double* out[kMaxPortsPerComponent];
  for (const ContinuousEntry& e : continuous_) {
    GatherInputs(e, xdot, scratch, in);
    e.component->CalcInitialState(in, x0 + e.state_offset);
    std::memcpy(xtmp, x0, sizeof(double) * num_states_);
    for (std::size_t i = 0; i < e.output_offsets.size(); ++i) {
      out[i] = e.output_offsets[i] >= 0 ? scratch + e.output_offsets[i] : nullptr;
    }
    e.component->CalcContinuous(0.0, xtmp + e.state_offset, in, out, xdot + e.state_offset);
  }
}

void Diagram::Roots(double t, const double* x, double* g) const {
  double scratch[kMaxPortValues];
  double xdot[kMaxStates];
  Evaluate(t, x, xdot, scratch);
  const double* in[kMaxPortsPerComponent];
  for (const ContinuousEntry& e : continuous_) {
    if (e.component->num_roots() == 0) continue;
    GatherInputs(e, xdot, scratch, in);
    e.component->CalcRoots(t, x + e.state_offset, in, g + e.root_offset);
  }
}

void Diagram::EvalContinuousOutput(const OutputPort& port, double t, const double* x,
                                   const double* xdot, double* out) const {
  if (port.derivative_offset() >= 0) {
    const int o = state_offset(port.owner()) + port.derivative_offset();
    std::memcpy(out, xdot + o, sizeof(double) * port.size());
    return;
  }
  auto it = port_value_offset_.find(&port);
  if (it == port_value_offset_.end()) {
    throw ConfigError("Diagram::EvalContinuousOutput: " + PortName(port) +
                      " is not a continuous output of this diagram");
  }
  double scratch[kMaxPortValues];
  double xd[kMaxStates];
  Evaluate(t, x, xd, scratch);
  std::memcpy(out, scratch + it->second, sizeof(double) * port.size());
}

const Stream& Diagram::SampledResult::at(const OutputPort& port) const {
  auto it = streams_.find(&port);
  if (it == streams_.end()) {
    throw ConfigError("Diagram::SampledResult::at: no stream for " + PortName(port));
  }
  return it->second;
}

Diagram::SampledResult Diagram::RunSampled(const SampledContext& context,
                                           std::vector<Stream> recorded) const {
  BT_DEMAND(recorded.size() == recorded_ports_.size());
  SampledResult result;
  for (std::size_t i = 0; i < recorded.size(); ++i) {
    BT_DEMAND(recorded[i].size == recorded_ports_[i]->size());
    result.streams_[recorded_ports_[i]] = std::move(recorded[i]);
  }
  for (const Component* c : sampled_) {
    std::vector<const Stream*> inputs;
    for (int i = 0; i < c->num_input_ports(); ++i) {
      inputs.push_back(&result.streams_.at(connections_.at(&c->input_port(i))));
    }
    std::vector<Stream> outputs(c->num_output_ports());
    c->CalcSampled(context, inputs, &outputs);
    for (int i = 0; i < c->num_output_ports(); ++i) {
      BT_DEMAND(outputs[i].size == c->output_port(i).size());
      result.streams_[&c->output_port(i)] = std::move(outputs[i]);
    }
  }
  return result;
}

}  // namespace bt::twin
