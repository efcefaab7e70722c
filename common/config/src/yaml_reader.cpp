#include "hil/config/yaml_reader.h"

#include <cmath>
#include <fstream>
#include <limits>

namespace hil::config {
namespace {

std::vector<std::string> split_dots(const std::string& s) {
  std::vector<std::string> parts;
  std::string cur;
  for (char c : s) {
    if (c == '.') {
      parts.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  parts.push_back(cur);
  return parts;
}

std::string scalar_text(const YAML::Node& n) {
  if (n.IsScalar()) return n.Scalar();
  if (n.IsSequence()) return "[sequence]";
  if (n.IsMap()) return "{map}";
  return "null";
}

std::string key_text(const YAML::Node& k) { return k.IsScalar() ? k.Scalar() : "<" + scalar_text(k) + " key>"; }

/// Every key that appears twice in one map, anywhere in `n` (yaml-cpp keeps
/// each pair of a mapping but looks up only the first: the second would be
/// silently ignored), and every key that is not a plain name (a map, a
/// sequence or null as a key: no config key is one, and yaml-cpp would throw
/// its own unnamed exception at the first lookup that meets it).
void find_duplicate_keys(const YAML::Node& n, const std::string& path, Problems& out) {
  if (n.IsMap()) {
    std::vector<std::pair<std::string, int>> seen;  // key, line (1-based)
    for (const auto& kv : n) {
      const std::string key = key_text(kv.first);
      const std::string full = path.empty() ? key : path + "." + key;
      const int line = kv.first.Mark().line + 1;
      if (!kv.first.IsScalar() || kv.first.Scalar().empty()) {
        const char* what = kv.first.IsMap() ? "a map" : kv.first.IsSequence() ? "a sequence" : "null";
        out.push_back({path.empty() ? "<top level>" : path, scalar_text(kv.second),
                       std::string("key at line ") + std::to_string(line) + " is " + what +
                           ": every key must be a plain name"});
        continue;
      }
      bool dup = false;
      for (const auto& [k, first_line] : seen) {
        if (k != key) continue;
        out.push_back({full, scalar_text(kv.second),
                       "duplicate key at line " + std::to_string(line) + " (first at line " +
                           std::to_string(first_line) + "); every key may appear once per map"});
        dup = true;
        break;
      }
      if (!dup) seen.emplace_back(key, line);
      find_duplicate_keys(kv.second, full, out);
    }
  } else if (n.IsSequence()) {
    for (std::size_t i = 0; i < n.size(); ++i) find_duplicate_keys(n[i], path + "[" + std::to_string(i) + "]", out);
  }
}

}  // namespace

void check_duplicate_keys(const YAML::Node& root, const std::string& where) {
  Problems problems;
  find_duplicate_keys(root, "", problems);
  throw_if_any(problems, where);
}

void apply_override(YAML::Node& root, const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw ConfigError("--set " + assignment + ": expected key.path=value");
  }
  const std::string key = assignment.substr(0, eq);
  const std::string value = assignment.substr(eq + 1);
  YAML::Node parsed;
  try {
    parsed = YAML::Load(value);
  } catch (const YAML::Exception& e) {
    throw ConfigError("--set " + assignment + ": value is not valid YAML: " + e.msg);
  }
  check_duplicate_keys(parsed, "--set " + key);
  const auto parts = split_dots(key);
  for (const auto& p : parts) {
    if (p.empty()) throw ConfigError("--set " + assignment + ": empty component in key '" + key + "'");
    if (p.find_first_of("[]") != std::string::npos) {
      throw ConfigError("--set " + assignment + ": '" + p +
                        "': a list's items cannot be set one by one; set the whole list, e.g. --set '" +
                        p.substr(0, p.find('[')) + "=[{...}, {...}]'");
    }
  }
  // yaml-cpp nodes are handles: walk by reassigning a handle, never by operator= on the node.
  std::vector<YAML::Node> chain{root};
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    YAML::Node next = chain.back()[parts[i]];
    if (next && !next.IsMap()) {
      throw ConfigError("--set " + assignment + ": '" + parts[i] + "' is not a map");
    }
    if (!next) {
      chain.back()[parts[i]] = YAML::Node(YAML::NodeType::Map);
      next = chain.back()[parts[i]];
    }
    chain.push_back(next);
  }
  chain.back()[parts.back()] = parsed;
}

YAML::Node load_yaml_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot open file");
  try {
    YAML::Node n = YAML::LoadFile(path);
    if (!n) n = YAML::Node(YAML::NodeType::Map);
    if (!n.IsMap()) throw ConfigError(path + ": top level must be a map of keys");
    check_duplicate_keys(n, path);
    return n;
  } catch (const YAML::Exception& e) {
    throw ConfigError(path + ":" + std::to_string(e.mark.line + 1) + ": YAML syntax error: " + e.msg);
  }
}

Section::Section(YamlReader* reader, YAML::Node node, std::string path)
    : reader_(reader), node_(std::move(node)), path_(std::move(path)) {}

std::string Section::path_of(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

// A default-constructed YAML::Node is a *defined* null; absence must be Undefined.
YAML::Node undefined_node() { return YAML::Node(YAML::NodeType::Undefined); }

YAML::Node Section::lookup(const std::string& key) const {
  if (!node_ || !node_.IsMap()) return undefined_node();
  const YAML::Node n = node_[key];
  if (n) reader_->mark(path_of(key));
  return n;
}

bool Section::has(const std::string& key) const { return node_ && node_.IsMap() && node_[key]; }

void Section::accept(const std::string& key) const {
  if (has(key)) {
    reader_->mark(path_of(key));
    reader_->accepted_.insert(path_of(key));
  }
}

void Section::add_problem(const std::string& key, const std::string& value, const std::string& why) const {
  reader_->problems_.push_back({path_of(key), value, why});
}

double Section::get_double(const std::string& key, double fallback) const {
  const YAML::Node n = lookup(key);
  if (!n) return fallback;
  try {
    if (!n.IsScalar()) throw YAML::Exception(YAML::Mark::null_mark(), "");
    const double v = n.as<double>();
    if (!std::isfinite(v)) {
      add_problem(key, scalar_text(n), "must be a finite number");
      return fallback;
    }
    return v;
  } catch (const YAML::Exception&) {
    add_problem(key, scalar_text(n), "must be a number");
    return fallback;
  }
}

int Section::get_int(const std::string& key, int fallback) const {
  const YAML::Node n = lookup(key);
  if (!n) return fallback;
  try {
    if (!n.IsScalar()) throw YAML::Exception(YAML::Mark::null_mark(), "");
    return n.as<int>();
  } catch (const YAML::Exception&) {
    add_problem(key, scalar_text(n), "must be an integer");
    return fallback;
  }
}

std::uint64_t Section::get_u64(const std::string& key, std::uint64_t fallback) const {
  const YAML::Node n = lookup(key);
  if (!n) return fallback;
  try {
    if (!n.IsScalar() || (!n.Scalar().empty() && n.Scalar()[0] == '-')) {
      throw YAML::Exception(YAML::Mark::null_mark(), "");
    }
    return n.as<std::uint64_t>();
  } catch (const YAML::Exception&) {
    add_problem(key, scalar_text(n), "must be a non-negative integer");
    return fallback;
  }
}

bool Section::get_bool(const std::string& key, bool fallback) const {
  const YAML::Node n = lookup(key);
  if (!n) return fallback;
  try {
    if (!n.IsScalar()) throw YAML::Exception(YAML::Mark::null_mark(), "");
    return n.as<bool>();
  } catch (const YAML::Exception&) {
    add_problem(key, scalar_text(n), "must be true or false");
    return fallback;
  }
}

std::string Section::get_string(const std::string& key, const std::string& fallback) const {
  const YAML::Node n = lookup(key);
  if (!n) return fallback;
  if (!n.IsScalar()) {
    add_problem(key, scalar_text(n), "must be a string");
    return fallback;
  }
  return n.Scalar();
}

std::string Section::get_choice(const std::string& key, const std::string& fallback,
                                const std::vector<std::string>& allowed) const {
  const std::string v = get_string(key, fallback);
  for (const auto& a : allowed) {
    if (a == v) return v;
  }
  std::string list;
  for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
  add_problem(key, v, "must be one of: " + list);
  return fallback;
}

std::vector<double> Section::get_doubles(const std::string& key, const std::vector<double>& fallback) const {
  const YAML::Node n = lookup(key);
  if (!n) return fallback;
  if (!n.IsSequence()) {
    add_problem(key, scalar_text(n), "must be a list of numbers");
    return fallback;
  }
  std::vector<double> out;
  for (std::size_t i = 0; i < n.size(); ++i) {
    try {
      const double v = n[i].as<double>();
      if (!std::isfinite(v)) throw YAML::Exception(YAML::Mark::null_mark(), "");
      out.push_back(v);
    } catch (const YAML::Exception&) {
      add_problem(key + "[" + std::to_string(i) + "]", scalar_text(n[i]), "must be a finite number");
    }
  }
  return out;
}

Section Section::child(const std::string& key) const {
  const YAML::Node n = lookup(key);
  if (n && !n.IsMap()) {
    add_problem(key, scalar_text(n), "must be a map of keys");
    return Section(reader_, undefined_node(), path_of(key));
  }
  return Section(reader_, n, path_of(key));
}

std::vector<Section> Section::items(const std::string& key) const {
  std::vector<Section> out;
  const YAML::Node n = lookup(key);
  if (!n || n.IsNull()) return out;  // absent, or `key:` with every item commented out
  if (!n.IsSequence()) {
    add_problem(key, scalar_text(n), "must be a list");
    return out;
  }
  for (std::size_t i = 0; i < n.size(); ++i) {
    const std::string item = key + "[" + std::to_string(i) + "]";
    if (!n[i].IsMap()) {
      add_problem(item, scalar_text(n[i]), "must be a map of keys");
      continue;
    }
    reader_->mark(path_of(item));
    out.push_back(Section(reader_, n[i], path_of(item)));
  }
  return out;
}

std::vector<std::string> Section::keys() const {
  std::vector<std::string> out;
  if (!node_ || !node_.IsMap()) return out;
  for (const auto& kv : node_) out.push_back(kv.first.as<std::string>());
  return out;
}

YamlReader::YamlReader(YAML::Node root, std::string where) : root_(std::move(root)), where_(std::move(where)) {}

Section YamlReader::root() { return Section(this, root_, ""); }

void YamlReader::add(const Problems& problems) {
  problems_.insert(problems_.end(), problems.begin(), problems.end());
}

void YamlReader::collect_unknown(const YAML::Node& node, const std::string& path) {
  if (node.IsSequence()) {
    // Only the items read as maps (Section::items); a list of numbers has no keys.
    for (std::size_t i = 0; i < node.size(); ++i) {
      const std::string item = path + "[" + std::to_string(i) + "]";
      if (used_.count(item) != 0 && accepted_.count(item) == 0) collect_unknown(node[i], item);
    }
    return;
  }
  if (!node.IsMap()) return;
  for (const auto& kv : node) {
    const std::string key = kv.first.as<std::string>();
    const std::string full = path.empty() ? key : path + "." + key;
    if (!used_.count(full)) {
      problems_.push_back({full, scalar_text(kv.second), "unknown key"});
    } else if (!accepted_.count(full)) {
      collect_unknown(kv.second, full);
    }
  }
}

void YamlReader::finish() {
  collect_unknown(root_, "");
  throw_if_any(problems_, where_);
}

}  // namespace hil::config
