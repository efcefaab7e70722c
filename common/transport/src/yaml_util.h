#pragma once
// Private YAML helpers of hil_transport: read one key of a map, record a
// Problem {key, value, why} instead of throwing, so a caller sees every
// problem of a node at once.

#include <yaml-cpp/yaml.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <utility>

#include "hil/core/problems.h"

namespace hil::transport::detail {

/// The node as text for a Problem's value.
inline std::string node_text(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return "<empty>";
  if (node.IsScalar()) return node.Scalar();
  YAML::Emitter out;
  out << YAML::Flow << node;
  return out.c_str();
}

/// Problems for keys of `map` not in `known`.
inline void check_unknown_keys(const YAML::Node& map, std::initializer_list<std::string_view> known,
                               const std::string& prefix, Problems& problems) {
  for (const auto& kv : map) {
    const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : node_text(kv.first);
    bool found = false;
    std::string expected;
    for (std::string_view k : known) {
      if (key == k) found = true;
      if (!expected.empty()) expected += ", ";
      expected += k;
    }
    if (!found) {
      problems.push_back({prefix + key, node_text(kv.second), "unknown key (known: " + expected + ")"});
    }
  }
}

/// True (and `out` set) if `node` is a scalar string; else a problem.
inline bool read_string(const YAML::Node& node, const std::string& key, std::string& out, Problems& problems) {
  if (!node.IsScalar()) {
    problems.push_back({key, node_text(node), "must be a string"});
    return false;
  }
  out = node.Scalar();
  return true;
}

template <class E, std::size_t N>
bool read_enum(const YAML::Node& node, const std::string& key,
               const std::array<std::pair<std::string_view, E>, N>& names, E& out, Problems& problems) {
  std::string expected;
  for (const auto& [name, value] : names) {
    if (!expected.empty()) expected += " | ";
    expected += name;
  }
  if (node.IsScalar()) {
    for (const auto& [name, value] : names) {
      if (node.Scalar() == name) {
        out = value;
        return true;
      }
    }
  }
  problems.push_back({key, node_text(node), "must be one of: " + expected});
  return false;
}

/// A finite double (YAML number).
inline bool read_double(const YAML::Node& node, const std::string& key, double& out, Problems& problems) {
  if (node.IsScalar()) {
    try {
      const double v = node.as<double>();
      if (std::isfinite(v)) {
        out = v;
        return true;
      }
    } catch (const YAML::Exception&) {
    }
  }
  problems.push_back({key, node_text(node), "must be a finite number"});
  return false;
}

/// A finite double, or `word` (e.g. "none", "infinite") meaning nullopt.
inline bool read_optional_double(const YAML::Node& node, const std::string& key, std::string_view word,
                                 std::optional<double>& out, Problems& problems) {
  if (node.IsScalar() && node.Scalar() == word) {
    out.reset();
    return true;
  }
  if (node.IsScalar()) {
    try {
      const double v = node.as<double>();
      if (std::isfinite(v)) {
        out = v;
        return true;
      }
    } catch (const YAML::Exception&) {
    }
  }
  problems.push_back({key, node_text(node), "must be a finite number of seconds or '" + std::string(word) + "'"});
  return false;
}

/// An integer in [lo, hi].
template <class I>
bool read_int(const YAML::Node& node, const std::string& key, I lo, I hi, I& out, Problems& problems) {
  if (node.IsScalar()) {
    try {
      const long long v = node.as<long long>();
      if (v >= static_cast<long long>(lo) && v <= static_cast<long long>(hi)) {
        out = static_cast<I>(v);
        return true;
      }
      problems.push_back({key, node.Scalar(),
                          "must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]"});
      return false;
    } catch (const YAML::Exception&) {
    }
  }
  problems.push_back({key, node_text(node), "must be an integer"});
  return false;
}

/// A string or a sequence of strings.
inline bool read_string_list(const YAML::Node& node, const std::string& key, std::vector<std::string>& out,
                             Problems& problems) {
  out.clear();
  if (node.IsScalar()) {
    out.push_back(node.Scalar());
    return true;
  }
  if (node.IsSequence()) {
    bool ok = true;
    for (std::size_t i = 0; i < node.size(); ++i) {
      if (node[i].IsScalar()) {
        out.push_back(node[i].Scalar());
      } else {
        problems.push_back({key + "[" + std::to_string(i) + "]", node_text(node[i]), "must be a string"});
        ok = false;
      }
    }
    return ok;
  }
  problems.push_back({key, node_text(node), "must be a string or a list of strings"});
  return false;
}

/// Strips a trailing '.' of a key prefix to name the node itself.
inline std::string node_key(const std::string& prefix, std::string_view fallback) {
  if (prefix.empty()) return std::string(fallback);
  if (prefix.back() == '.') return prefix.substr(0, prefix.size() - 1);
  return prefix;
}

}  // namespace hil::transport::detail
