#include "hil/monitor/schema_check.h"

#include <fstream>
#include <sstream>
#include <stdexcept>

namespace hil::monitor {

namespace {

bool has_type(const Json& v, const std::string& t) {
  if (t == "object") return v.is_object();
  if (t == "array") return v.is_array();
  if (t == "string") return v.is_string();
  if (t == "boolean") return v.is_boolean();
  if (t == "null") return v.is_null();
  if (t == "number") return v.is_number();
  if (t == "integer") {
    if (v.is_number_integer()) return true;
    return v.is_number_float() && v.get<double>() == static_cast<double>(static_cast<long long>(v.get<double>()));
  }
  return false;
}

void check(const Json& root, const Json& schema, const Json& v, const std::string& path,
           std::vector<std::string>& errs, int depth) {
  if (depth > 64) {
    errs.push_back(path + ": schema nesting too deep");
    return;
  }
  if (schema.is_boolean()) {
    if (!schema.get<bool>()) errs.push_back(path + ": not allowed");
    return;
  }
  if (!schema.is_object()) return;
  if (const auto r = schema.find("$ref"); r != schema.end()) {
    const std::string ref = r->get<std::string>();
    const std::string prefix = "#/$defs/";
    if (ref.rfind(prefix, 0) != 0 || !root.contains("$defs") || !root["$defs"].contains(ref.substr(prefix.size()))) {
      errs.push_back(path + ": unresolvable $ref " + ref);
      return;
    }
    check(root, root["$defs"][ref.substr(prefix.size())], v, path, errs, depth + 1);
  }
  if (const auto t = schema.find("type"); t != schema.end()) {
    bool ok = false;
    std::string names;
    if (t->is_string()) {
      ok = has_type(v, t->get<std::string>());
      names = t->get<std::string>();
    } else {
      for (const auto& x : *t) {
        ok = ok || has_type(v, x.get<std::string>());
        names += (names.empty() ? "" : "|") + x.get<std::string>();
      }
    }
    if (!ok) {
      errs.push_back(path + ": expected " + names + ", got " + std::string(v.type_name()));
      return;
    }
  }
  if (const auto e = schema.find("enum"); e != schema.end()) {
    bool ok = false;
    for (const auto& x : *e) ok = ok || x == v;
    if (!ok) errs.push_back(path + ": " + v.dump() + " not in enum " + e->dump());
  }
  if (const auto c = schema.find("const"); c != schema.end() && *c != v) {
    errs.push_back(path + ": expected " + c->dump() + ", got " + v.dump());
  }
  if (const auto mn = schema.find("minimum"); mn != schema.end() && v.is_number() &&
                                              v.get<double>() < mn->get<double>()) {
    errs.push_back(path + ": " + v.dump() + " < minimum " + mn->dump());
  }
  if (v.is_object()) {
    if (const auto req = schema.find("required"); req != schema.end()) {
      for (const auto& k : *req) {
        if (!v.contains(k.get<std::string>())) errs.push_back(path + ": missing required '" + k.get<std::string>() + "'");
      }
    }
    const auto props = schema.find("properties");
    const auto extra = schema.find("additionalProperties");
    for (const auto& [k, child] : v.items()) {
      const std::string cp = path + "/" + k;
      if (props != schema.end() && props->contains(k)) {
        check(root, (*props)[k], child, cp, errs, depth + 1);
      } else if (extra != schema.end()) {
        check(root, *extra, child, cp, errs, depth + 1);
      }
    }
  }
  if (v.is_array()) {
    if (const auto items = schema.find("items"); items != schema.end()) {
      for (std::size_t i = 0; i < v.size(); ++i) check(root, *items, v[i], path + "/" + std::to_string(i), errs, depth + 1);
    }
  }
}

}  // namespace

std::vector<std::string> validate_schema(const Json& schema, const Json& doc) {
  std::vector<std::string> errs;
  check(schema, schema, doc, "", errs, 0);
  return errs;
}

Json read_json_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::stringstream ss;
  ss << in.rdbuf();
  try {
    return Json::parse(ss.str());
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
}

}  // namespace hil::monitor
