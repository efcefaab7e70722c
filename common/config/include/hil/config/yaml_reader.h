#pragma once
/// @file yaml_reader.h
/// Strict YAML reading for scenario and rig files.
///
/// Every value read is recorded, so `finish()` can report every key nobody
/// asked for (a typo is an error, never a silently ignored setting). Type
/// errors are collected, not thrown one by one: the user sees every problem
/// of a file at once, each naming the dotted key and the file.

#include <yaml-cpp/yaml.h>

#include <memory>
#include <set>
#include <string>
#include <vector>

#include "hil/core/problems.h"

namespace hil::config {

/// Applies `key.path=value` overrides (value parsed as YAML) onto a tree,
/// creating maps as needed. @throws ConfigError on a malformed override.
void apply_override(YAML::Node& root, const std::string& assignment);

/// Loads a YAML file. @throws ConfigError naming the file on I/O or syntax
/// errors, and on a key that appears twice in one map (every duplicate at
/// once, each with its dotted key and line: yaml-cpp itself would silently
/// keep the first). Scenario and rig files (processes: included) load here.
YAML::Node load_yaml_file(const std::string& path);

/// Throws ConfigError (prefixed by `where`) if any map in `root` has a key twice.
void check_duplicate_keys(const YAML::Node& root, const std::string& where);

class YamlReader;

/// A map inside the document, addressed by its dotted path.
class Section {
 public:
  bool has(const std::string& key) const;
  double get_double(const std::string& key, double fallback) const;
  int get_int(const std::string& key, int fallback) const;
  std::uint64_t get_u64(const std::string& key, std::uint64_t fallback) const;
  bool get_bool(const std::string& key, bool fallback) const;
  std::string get_string(const std::string& key, const std::string& fallback) const;
  /// A string that must be one of `allowed`.
  std::string get_choice(const std::string& key, const std::string& fallback,
                         const std::vector<std::string>& allowed) const;
  std::vector<double> get_doubles(const std::string& key, const std::vector<double>& fallback) const;
  /// A child map (an empty section if absent). Marks the key as used.
  Section child(const std::string& key) const;
  /// A list of maps (empty if absent), each a Section keyed `key[i]`; an
  /// item that is not a map is a problem. Their keys are checked like any.
  std::vector<Section> items(const std::string& key) const;
  /// Keys present in this map (for maps keyed by name, e.g. processes).
  std::vector<std::string> keys() const;
  /// Marks a key as used without reading it (handled elsewhere).
  void accept(const std::string& key) const;
  std::string path_of(const std::string& key) const;
  const YAML::Node& node() const { return node_; }
  void add_problem(const std::string& key, const std::string& value, const std::string& why) const;

 private:
  friend class YamlReader;
  Section(YamlReader* reader, YAML::Node node, std::string path);
  YAML::Node lookup(const std::string& key) const;

  YamlReader* reader_;
  YAML::Node node_;
  std::string path_;
};

class YamlReader {
 public:
  /// @param where  the file name, used in every message
  YamlReader(YAML::Node root, std::string where);

  Section root();
  /// Collects unknown keys, then throws ConfigError if anything is wrong.
  void finish();
  /// Adds problems found by a params struct's validate().
  void add(const Problems& problems);
  const std::string& where() const { return where_; }

 private:
  friend class Section;
  void mark(const std::string& path) { used_.insert(path); }
  void collect_unknown(const YAML::Node& node, const std::string& path);

  YAML::Node root_;
  std::string where_;
  std::set<std::string> used_;
  std::set<std::string> accepted_;  ///< subtrees handled elsewhere: not checked for unknown keys
  Problems problems_;
};

}  // namespace hil::config
