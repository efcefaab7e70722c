#pragma once
/// @file undecodable.h
/// Messages whose recorded bytes do not decode as their topic's type, kept by
/// topic and message id so that a message is counted once however many
/// exports (per-topic CSV, run.csv, MCAP) read it, and a warning can name
/// where they are.

#include <cstdint>
#include <map>
#include <set>
#include <string>

namespace hil::recording {

class UndecodableLog {
 public:
  void add(const std::string& topic, std::int64_t message_id) { ids_[topic].insert(message_id); }
  void merge(const UndecodableLog& other) {
    for (const auto& [topic, ids] : other.ids_) ids_[topic].insert(ids.begin(), ids.end());
  }
  /// Distinct messages.
  std::uint64_t total() const noexcept {
    std::uint64_t n = 0;
    for (const auto& [topic, ids] : ids_) n += ids.size();
    return n;
  }
  bool empty() const noexcept { return ids_.empty(); }
  /// "hil/valve_command: 2 (message ids 17, 18)": topics in name order, at most 5 ids each.
  std::string summary() const;
  const std::map<std::string, std::set<std::int64_t>>& by_topic() const noexcept { return ids_; }

 private:
  std::map<std::string, std::set<std::int64_t>> ids_;
};

}  // namespace hil::recording
