#include "services/bt/blackboard.hpp"

#include <ranges>

namespace tiago::bt {

Blackboard::Blackboard(std::shared_ptr<Blackboard> parent, std::map<std::string, std::string, std::less<>> remapping,
                       bool autoremap, std::map<std::string, std::any, std::less<>> local_values)
    : parent_(std::move(parent)),
      remapping_(std::move(remapping)),
      autoremap_(autoremap),
      local_keys_(std::views::keys(local_values).begin(), std::views::keys(local_values).end()),
      entries_(std::move(local_values)) {
  if (!parent_) throw std::invalid_argument("Blackboard: a remapped blackboard needs a parent");
}

std::pair<Blackboard*, std::string> Blackboard::resolve(std::string_view key) const {
  if (parent_) {
    if (const auto it = remapping_.find(key); it != remapping_.end()) return parent_->resolve(it->second);
    if (autoremap_ && !key.starts_with('_') && !local_keys_.contains(key)) return parent_->resolve(key);
  }
  // Resolution only finds the owner; whether it is then written is up to
  // the (non-const) caller, so handing out a mutable pointer is sound.
  return {const_cast<Blackboard*>(this), std::string(key)};
}

std::any Blackboard::get_any(std::string_view key) const {
  const auto [owner, name] = resolve(key);
  const std::lock_guard lock(owner->mutex_);
  const auto it = owner->entries_.find(name);
  return it == owner->entries_.end() ? std::any{} : it->second;
}

void Blackboard::set_any(std::string_view key, std::any value) {
  if (!value.has_value()) throw std::invalid_argument("Blackboard: empty value for key '" + std::string(key) + "'");
  const auto [owner, name] = resolve(key);
  const std::lock_guard lock(owner->mutex_);
  const auto it = owner->entries_.find(name);
  if (it == owner->entries_.end()) {
    owner->entries_.emplace(name, std::move(value));
    return;
  }
  if (it->second.type() != value.type())
    throw std::runtime_error("blackboard key " + describe_key(key) + " holds " + type_name(it->second.type()) +
                             ", cannot set it to " + type_name(value.type()));
  it->second = std::move(value);
}

void Blackboard::erase(std::string_view key) {
  const auto [owner, name] = resolve(key);
  const std::lock_guard lock(owner->mutex_);
  if (const auto it = owner->entries_.find(name); it != owner->entries_.end()) owner->entries_.erase(it);
}

std::vector<std::string> Blackboard::local_keys() const {
  const std::lock_guard lock(mutex_);
  std::vector<std::string> keys;
  for (const auto& [key, value] : entries_) keys.push_back(key);
  return keys;
}

std::string Blackboard::describe_key(std::string_view key) const {
  const auto [owner, name] = resolve(key);
  const std::string quoted = "'" + std::string(key) + "'";
  if (owner == this) return quoted;
  return quoted + " (remapped to '" + name + "' in a parent tree)";
}

std::runtime_error Blackboard::missing_key(std::string_view key) const {
  return std::runtime_error("blackboard key " + describe_key(key) + " is not set");
}

std::runtime_error Blackboard::wrong_type(std::string_view key, const std::type_info& held,
                                          const std::type_info& wanted) const {
  return std::runtime_error("blackboard key " + describe_key(key) + " holds " + type_name(held) + ", not " + type_name(wanted));
}

}  // namespace tiago::bt
