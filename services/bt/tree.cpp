#include "services/bt/tree.hpp"

#include <stdexcept>

namespace tiago::bt {
namespace {

void visit_node(Node& node, int depth, const std::function<void(Node&, int)>& visit) {
  visit(node, depth);
  for (const auto& child : node.children()) visit_node(*child, depth + 1, visit);
}

}  // namespace

Tree::Tree(std::unique_ptr<Node> root, std::shared_ptr<Blackboard> blackboard)
    : root_(std::move(root)), blackboard_(std::move(blackboard)), callback_(std::make_unique<StatusCallback>()) {
  if (!root_) throw std::invalid_argument("Tree: null root");
  if (!blackboard_) throw std::invalid_argument("Tree: null blackboard");
  visit_node(*root_, 0, [this](Node& node, int) { node.observer_ = callback_.get(); });
}

Tree& Tree::operator=(Tree&& other) noexcept {
  if (this != &other) {
    if (root_) root_->halt();
    root_ = std::move(other.root_);
    blackboard_ = std::move(other.blackboard_);
    callback_ = std::move(other.callback_);
  }
  return *this;
}

Tree::~Tree() {
  if (!root_) return;  // moved from
  try {
    root_->halt();
  } catch (...) {
    // A destructor must not throw; the nodes' own halts report their errors.
  }
}

Status Tree::tick_once() {
  try {
    return root_->tick();
  } catch (...) {
    halt();
    throw;
  }
}

Status Tree::tick_until_done(int max_ticks, const std::function<void()>& between_ticks) {
  Status result = Status::kRunning;
  for (int i = 0; i < max_ticks; ++i) {
    if (i > 0 && between_ticks) between_ticks();
    result = tick_once();
    if (result != Status::kRunning) break;
  }
  return result;
}

void Tree::halt() { root_->halt(); }

void Tree::visit(const std::function<void(const Node& node, int depth)>& visit) const {
  visit_node(*root_, 0, [&visit](Node& node, int depth) { visit(node, depth); });
}

std::size_t Tree::size() const {
  std::size_t n = 0;
  visit([&n](const Node&, int) { ++n; });
  return n;
}

void Tree::set_status_callback(StatusCallback callback) { *callback_ = std::move(callback); }

}  // namespace tiago::bt
