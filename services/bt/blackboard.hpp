#pragma once
/// @file
/// The blackboard: typed values by key that the nodes of a tree share
/// (waypoints, poses, detections, the current jar). A value keeps the type
/// it was first set with. A SubTree has a blackboard of its own whose keys
/// are remapped to its parent's, as in BehaviorTree.CPP v4.

#include "services/bt/ports.hpp"

#include <any>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace tiago::bt {

class Blackboard {
 public:
  /// A root blackboard.
  Blackboard() = default;

  /// A SubTree's blackboard. A key in `remapping` (this blackboard's key ->
  /// the parent's key) is read and written in the parent. With `autoremap`,
  /// so is every other key that does not start with '_' and is not in
  /// `local_values`, under its own name. `local_values` are set here (a
  /// SubTree's literals). The remapping is fixed for the blackboard's life.
  /// @throws std::invalid_argument if `parent` is null.
  Blackboard(std::shared_ptr<Blackboard> parent, std::map<std::string, std::string, std::less<>> remapping,
             bool autoremap, std::map<std::string, std::any, std::less<>> local_values = {});

  Blackboard(const Blackboard&) = delete;
  Blackboard& operator=(const Blackboard&) = delete;

  /// Sets `key`, which must be unset or already hold a T.
  /// @throws std::runtime_error if `key` holds a value of another type.
  template <class T>
  void set(std::string_view key, T value) {
    set_any(key, std::any(std::move(value)));
  }

  /// The value of `key`.
  /// @throws std::runtime_error if `key` is not set or holds another type
  /// (the message names the key, the type held and the type asked for).
  template <class T>
  T get(std::string_view key) const {
    std::any value = get_any(key);
    if (!value.has_value()) throw missing_key(key);
    if (value.type() != typeid(T)) throw wrong_type(key, value.type(), typeid(T));
    return std::any_cast<T>(std::move(value));
  }

  /// The value of `key`, or nothing if it is not set.
  /// @throws std::runtime_error if `key` holds another type.
  template <class T>
  std::optional<T> get_optional(std::string_view key) const {
    std::any value = get_any(key);
    if (!value.has_value()) return std::nullopt;
    if (value.type() != typeid(T)) throw wrong_type(key, value.type(), typeid(T));
    return std::any_cast<T>(std::move(value));
  }

  bool has(std::string_view key) const { return get_any(key).has_value(); }

  /// Unsets `key` (where it is remapped to: in the parent); no-op if unset.
  void erase(std::string_view key);

  /// A copy of the value of `key`; empty if it is not set.
  std::any get_any(std::string_view key) const;

  /// Sets `key` to `value` (not empty).
  /// @throws std::runtime_error if `key` holds a value of another type.
  void set_any(std::string_view key, std::any value);

  /// The keys set in this blackboard itself (not through remapping), sorted.
  std::vector<std::string> local_keys() const;

  /// `key` quoted, and where it is remapped to if it lives in a parent:
  /// "'goal' (remapped to 'waypoint' in a parent tree)". For messages.
  std::string describe_key(std::string_view key) const;

 private:
  /// The blackboard that holds `key`, and the key's name there.
  std::pair<Blackboard*, std::string> resolve(std::string_view key) const;
  std::runtime_error missing_key(std::string_view key) const;
  std::runtime_error wrong_type(std::string_view key, const std::type_info& held, const std::type_info& wanted) const;

  std::shared_ptr<Blackboard> parent_;
  std::map<std::string, std::string, std::less<>> remapping_;
  bool autoremap_{false};
  std::set<std::string, std::less<>> local_keys_;  // never autoremapped

  mutable std::mutex mutex_;  // guards entries_
  std::map<std::string, std::any, std::less<>> entries_;
};

}  // namespace tiago::bt
