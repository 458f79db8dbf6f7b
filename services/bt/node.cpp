#include "services/bt/node.hpp"

#include <stdexcept>

namespace tiago::bt {

std::string_view to_string(Status status) {
  switch (status) {
    case Status::kIdle: return "IDLE";
    case Status::kRunning: return "RUNNING";
    case Status::kSuccess: return "SUCCESS";
    case Status::kFailure: return "FAILURE";
  }
  return "?";
}

std::string_view to_string(NodeKind kind) {
  switch (kind) {
    case NodeKind::kAction: return "Action";
    case NodeKind::kCondition: return "Condition";
    case NodeKind::kControl: return "Control";
    case NodeKind::kDecorator: return "Decorator";
    case NodeKind::kSubTree: return "SubTree";
  }
  return "?";
}

Node::Node(NodeConfig config) : config_(std::move(config)) {
  if (config_.type.empty()) config_.type = config_.name;
  if (config_.name.empty()) config_.name = config_.type;
  if (!config_.blackboard) config_.blackboard = std::make_shared<Blackboard>();
  if (!config_.context) config_.context = std::make_shared<TreeContext>();
}

Status Node::tick() {
  Status result = Status::kIdle;
  try {
    result = do_tick();
  } catch (...) {
    // The exception unwinds through every ancestor, and each stops what it
    // has running, so that no action is left running behind an error.
    // Controls and decorators reset even when not marked running: on their
    // first tick the status is not set yet, but children may run.
    try {
      if (status_ == Status::kRunning || !children().empty()) do_halt();
    } catch (...) {
      // The first error is the one to report.
    }
    set_status(Status::kIdle);
    throw;
  }
  if (result == Status::kIdle) throw std::logic_error(describe() + " answered IDLE to a tick");
  set_status(result);
  return result;
}

void Node::halt() {
  if (status_ == Status::kRunning) do_halt();
  set_status(Status::kIdle);
}

void Node::set_status(Status status) {
  const Status previous = status_;
  status_ = status;
  if (previous != status && observer_ != nullptr && *observer_) (*observer_)(*this, previous, status);
}

std::string Node::describe() const {
  std::string text = config_.type;
  if (config_.name != config_.type) text += " '" + config_.name + "'";
  if (config_.line > 0) text += " (" + config_.source + ":" + std::to_string(config_.line) + ")";
  return text;
}

double Node::now() const {
  if (!config_.context->clock) throw std::logic_error(describe() + " needs the tree's clock, and the tree has none");
  return config_.context->clock();
}

const PortInfo& Node::port_info(std::string_view port, std::type_index wanted) const {
  for (const PortInfo& info : config_.ports) {
    if (info.name != port) continue;
    if (info.type != wanted)
      throw std::logic_error(describe() + ": port '" + info.name + "' is declared as " + type_name(info.type) +
                             ", used as " + type_name(wanted));
    return info;
  }
  throw std::logic_error(describe() + " has no port '" + std::string(port) + "'");
}

std::any Node::read_port(std::string_view port, std::type_index wanted, bool required) const {
  const PortInfo& info = port_info(port, wanted);
  if (info.direction == PortDirection::kOutput)
    throw std::logic_error(describe() + ": port '" + info.name + "' is an output, not an input");
  const auto it = config_.port_values.find(port);
  if (it == config_.port_values.end()) {
    if (info.default_value.has_value()) return info.default_value;
    throw std::runtime_error(describe() + ": input port '" + info.name + "' is not given");
  }
  const PortValue& value = it->second;
  if (value.key.empty()) return value.literal;

  std::any held = config_.blackboard->get_any(value.key);
  if (!held.has_value()) {
    if (!required) return {};
    throw std::runtime_error(describe() + ": input port '" + info.name + "' reads blackboard key " +
                             config_.blackboard->describe_key(value.key) + ", which is not set");
  }
  if (held.type() == wanted) return held;
  // A SubTree's literal (`<SubTree ID="x" goal="1;2"/>`) reaches the
  // subtree's blackboard as a string; convert it as the XML would have.
  if (held.type() == typeid(std::string) && info.from_string) {
    try {
      return info.from_string(std::any_cast<const std::string&>(held));
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(describe() + ": input port '" + info.name + "' reads blackboard key " +
                               config_.blackboard->describe_key(value.key) + ": " + e.what());
    }
  }
  throw std::runtime_error(describe() + ": input port '" + info.name + "' reads blackboard key " +
                           config_.blackboard->describe_key(value.key) + ", which holds " + type_name(held.type()) +
                           ", not " + type_name(wanted));
}

bool Node::write_port(std::string_view port, std::any value) {
  const PortInfo& info = port_info(port, value.type());
  if (info.direction == PortDirection::kInput)
    throw std::logic_error(describe() + ": port '" + info.name + "' is an input, not an output");
  const auto it = config_.port_values.find(port);
  if (it == config_.port_values.end()) return false;
  if (it->second.key.empty())
    throw std::logic_error(describe() + ": output port '" + info.name + "' has a literal, not a {key}");
  try {
    config_.blackboard->set_any(it->second.key, std::move(value));
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(describe() + ": output port '" + info.name + "': " + e.what());
  }
  return true;
}

void ControlNode::add_child(std::unique_ptr<Node> child) {
  if (!child) throw std::invalid_argument(describe() + ": null child");
  children_.push_back(std::move(child));
}

void ControlNode::reset_children() {
  for (const auto& c : children_) c->halt();
}

Node& DecoratorNode::child() {
  if (!child_) throw std::logic_error(describe() + " has no child");
  return *child_;
}

}  // namespace tiago::bt
