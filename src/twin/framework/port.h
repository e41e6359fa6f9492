// Named, sized ports through which twin components exchange signals.
#pragma once

#include <string>

namespace bt::twin {

class Component;

/// When a port's value exists.
///  * kContinuous: a function of (t, x), evaluated inside every right-hand-side call.
///  * kSampled: a stream at the output rate fs, produced after integration (noise, sensors).
/// A continuous output may feed a sampled input (it is then sampled at the internal rate);
/// the reverse is a wiring error.
enum class PortRate { kContinuous, kSampled };

struct PortSpec {
  std::string name;
  int size = 1;
  PortRate rate = PortRate::kContinuous;
};

class InputPort {
 public:
  InputPort(const Component* owner, int index, PortSpec spec)
      : owner_(owner), index_(index), spec_(std::move(spec)) {}
  const Component& owner() const { return *owner_; }
  int index() const { return index_; }
  const std::string& name() const { return spec_.name; }
  int size() const { return spec_.size; }
  PortRate rate() const { return spec_.rate; }

 private:
  const Component* owner_;
  int index_;
  PortSpec spec_;
};

class OutputPort {
 public:
  OutputPort(const Component* owner, int index, PortSpec spec, int derivative_offset)
      : owner_(owner),
        index_(index),
        spec_(std::move(spec)),
        derivative_offset_(derivative_offset) {}
  const Component& owner() const { return *owner_; }
  int index() const { return index_; }
  const std::string& name() const { return spec_.name; }
  int size() const { return spec_.size; }
  PortRate rate() const { return spec_.rate; }
  /// >= 0 when the value is a slice of the owner's state derivative (e.g. accelerations):
  /// the diagram then reads it from x' without evaluating anything again.
  int derivative_offset() const { return derivative_offset_; }

 private:
  const Component* owner_;
  int index_;
  PortSpec spec_;
  int derivative_offset_;
};

}  // namespace bt::twin
