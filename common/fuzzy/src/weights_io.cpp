#include "hil/fuzzy/weights_io.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <initializer_list>
#include <sstream>
#include <stdexcept>

#include "format.h"

namespace hil::fuzzy {

namespace {

using json = nlohmann::ordered_json;

[[noreturn]] void fail(const std::string& field, const std::string& why) {
  throw std::invalid_argument("fuzzy weights: field '" + field + "': " + why);
}

std::string join(const std::string& path, const std::string& key) { return path.empty() ? key : path + "." + key; }

void require_object(const json& j, const std::string& field) {
  if (!j.is_object()) fail(field, "must be a JSON object");
}

// Strict: an unknown key is almost always a typo that would otherwise be ignored.
void check_keys(const json& obj, const std::string& path, std::initializer_list<const char*> allowed) {
  for (auto it = obj.begin(); it != obj.end(); ++it) {
    bool ok = false;
    for (const char* a : allowed) ok = ok || it.key() == a;
    if (!ok) fail(join(path, it.key()), "unknown key");
  }
  for (const char* a : allowed)
    if (!obj.contains(a)) fail(join(path, a), "missing");
}

double number(const json& j, const std::string& field) {
  if (!j.is_number()) fail(field, "must be a number");
  const double v = j.get<double>();
  if (!std::isfinite(v)) fail(field, "must be finite");
  return v;
}

std::size_t count(const json& j, const std::string& field) {
  if (!j.is_number_integer()) fail(field, "must be a non-negative integer");
  const auto v = j.get<long long>();
  if (v < 0 || v > 100000) fail(field, "must be an integer in [0, 100000]");
  return static_cast<std::size_t>(v);
}

std::string text(const json& j, const std::string& field) {
  if (!j.is_string()) fail(field, "must be a string");
  return j.get<std::string>();
}

Eigen::VectorXd vector(const json& j, const std::string& field, Eigen::Index n) {
  if (!j.is_array()) fail(field, "must be an array");
  if (static_cast<Eigen::Index>(j.size()) != n)
    fail(field, "has " + std::to_string(j.size()) + " entries, the shape needs " + std::to_string(n));
  Eigen::VectorXd v(n);
  for (Eigen::Index i = 0; i < n; ++i)
    v(i) = number(j[static_cast<std::size_t>(i)], field + "[" + std::to_string(i) + "]");
  return v;
}

// rows arrays of cols numbers; JSON row r -> matrix row r.
Eigen::MatrixXd matrix(const json& j, const std::string& field, Eigen::Index rows, Eigen::Index cols) {
  if (!j.is_array()) fail(field, "must be an array of arrays");
  if (static_cast<Eigen::Index>(j.size()) != rows)
    fail(field, "has " + std::to_string(j.size()) + " rows, the shape needs " + std::to_string(rows));
  Eigen::MatrixXd m(rows, cols);
  for (Eigen::Index r = 0; r < rows; ++r) {
    const std::string row_field = field + "[" + std::to_string(r) + "]";
    m.row(r) = vector(j[static_cast<std::size_t>(r)], row_field, cols).transpose();
  }
  return m;
}

json matrix_json(const Eigen::Map<const Eigen::MatrixXd>& m) {
  json rows = json::array();
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    json row = json::array();
    for (Eigen::Index c = 0; c < m.cols(); ++c) row.push_back(m(r, c));
    rows.push_back(std::move(row));
  }
  return rows;
}

json vector_json(const Eigen::VectorXd& v) {
  json a = json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(v(i));
  return a;
}

}  // namespace

std::string weights_to_json(const Network& net, const GainRanges& ranges, const hil::Gains& base) {
  const NetworkConfig& cfg = net.config();
  json j;
  j["format"] = kWeightsFormatName;
  j["format_version"] = kWeightsFormatVersion;
  j["type"] = to_string(cfg.shape.type);
  j["reducer"] = to_string(cfg.reducer);
  json shape;
  shape["n_external"] = cfg.shape.n_external;
  shape["n_outputs"] = cfg.shape.n_outputs;
  shape["n_rules"] = cfg.shape.n_rules;
  shape["recurrent_outputs"] = cfg.shape.recurrent_outputs;
  j["shape"] = std::move(shape);
  j["normalisation"] = {{"offset", vector_json(cfg.normalisation.offset)},
                        {"scale", vector_json(cfg.normalisation.scale)}};
  j["limits"] = {{"sigma_min", cfg.limits.sigma_min}, {"sigma_w_min", cfg.limits.sigma_w_min}};
  json gr;
  json bg;
  for (std::size_t k = 0; k < kGainCount; ++k) {
    const GainRange& r = ranges.range[k];
    gr[gain_name(k)] = {{"lo", r.lo}, {"hi", r.hi}, {"scale", r.scale == GainScale::log ? "log" : "linear"}};
    bg[gain_name(k)] = gain_value(base, k);
  }
  j["gain_ranges"] = std::move(gr);
  j["base_gains"] = std::move(bg);
  j["antecedents"] = {{"c1", matrix_json(net.block(ParamKind::c1))},
                      {"c2", matrix_json(net.block(ParamKind::c2))},
                      {"sigma", matrix_json(net.block(ParamKind::sigma))}};
  j["consequents"] = {{"cw1", matrix_json(net.block(ParamKind::cw1))},
                      {"cw2", matrix_json(net.block(ParamKind::cw2))},
                      {"sigma_w", matrix_json(net.block(ParamKind::sigma_w))}};
  return j.dump(2) + "\n";
}

WeightsFile weights_from_json(std::string_view text_in) {
  json j;
  try {
    j = json::parse(text_in.begin(), text_in.end());
  } catch (const json::exception& e) {  // parse_error, and out_of_range for e.g. 1e400
    fail("(document)", std::string("not valid JSON: ") + e.what());
  }
  require_object(j, "(document)");
  check_keys(j, "", {"format", "format_version", "type", "reducer", "shape", "normalisation", "limits",
                     "gain_ranges", "base_gains", "antecedents", "consequents"});

  if (text(j["format"], "format") != kWeightsFormatName)
    fail("format", std::string("must be \"") + kWeightsFormatName + "\"");
  if (!j["format_version"].is_number_integer() || j["format_version"].get<long long>() != kWeightsFormatVersion)
    fail("format_version", "unsupported; this build reads version " + std::to_string(kWeightsFormatVersion));

  NetworkConfig cfg;
  const std::string type = text(j["type"], "type");
  if (type == "type1") cfg.shape.type = FuzzyType::type1;
  else if (type == "type2") cfg.shape.type = FuzzyType::type2;
  else fail("type", "must be \"type1\" or \"type2\", found \"" + type + "\"");
  const std::string red = text(j["reducer"], "reducer");
  if (!parse_reducer(red.c_str(), cfg.reducer)) fail("reducer", "must be \"km\", \"ekm\" or \"eiasc\", found \"" + red + "\"");

  const json& sh = j["shape"];
  require_object(sh, "shape");
  check_keys(sh, "shape", {"n_external", "n_outputs", "n_rules", "recurrent_outputs"});
  cfg.shape.n_external = count(sh["n_external"], "shape.n_external");
  cfg.shape.n_outputs = count(sh["n_outputs"], "shape.n_outputs");
  cfg.shape.n_rules = count(sh["n_rules"], "shape.n_rules");
  if (cfg.shape.n_outputs != 5 && cfg.shape.n_outputs != kGainCount)
    fail("shape.n_outputs", "a tuner has 5 (lambda1..5) or 9 (+ eps/phi) outputs, found " +
                                std::to_string(cfg.shape.n_outputs));
  const json& rec = sh["recurrent_outputs"];
  if (!rec.is_array()) fail("shape.recurrent_outputs", "must be an array of output indices");
  for (std::size_t i = 0; i < rec.size(); ++i)
    cfg.shape.recurrent_outputs.push_back(count(rec[i], "shape.recurrent_outputs[" + std::to_string(i) + "]"));
  {
    const auto p = cfg.shape.validate();
    if (!p.empty()) fail(p.front().key, p.front().why + " (" + p.front().value + ")");
  }
  const auto n_in = static_cast<Eigen::Index>(cfg.shape.n_inputs());
  const auto m = static_cast<Eigen::Index>(cfg.shape.n_rules);
  const auto K = static_cast<Eigen::Index>(cfg.shape.n_outputs);

  const json& nm = j["normalisation"];
  require_object(nm, "normalisation");
  check_keys(nm, "normalisation", {"offset", "scale"});
  cfg.normalisation.offset = vector(nm["offset"], "normalisation.offset", n_in);
  cfg.normalisation.scale = vector(nm["scale"], "normalisation.scale", n_in);

  const json& lim = j["limits"];
  require_object(lim, "limits");
  check_keys(lim, "limits", {"sigma_min", "sigma_w_min"});
  cfg.limits.sigma_min = number(lim["sigma_min"], "limits.sigma_min");
  cfg.limits.sigma_w_min = number(lim["sigma_w_min"], "limits.sigma_w_min");
  {
    const auto p = cfg.validate();
    if (!p.empty()) fail(p.front().key, p.front().why + " (" + p.front().value + ")");
  }

  GainRanges ranges;
  hil::Gains base;
  const json& gr = j["gain_ranges"];
  const json& bg = j["base_gains"];
  require_object(gr, "gain_ranges");
  require_object(bg, "base_gains");
  check_keys(gr, "gain_ranges", {"lambda1", "lambda2", "lambda3", "lambda4", "lambda5", "eps_force", "phi_force",
                                 "eps_valve", "phi_valve"});
  check_keys(bg, "base_gains", {"lambda1", "lambda2", "lambda3", "lambda4", "lambda5", "eps_force", "phi_force",
                                "eps_valve", "phi_valve"});
  for (std::size_t k = 0; k < kGainCount; ++k) {
    const std::string name = gain_name(k);
    const json& r = gr[name];
    const std::string path = "gain_ranges." + name;
    require_object(r, path);
    check_keys(r, path, {"lo", "hi", "scale"});
    ranges.range[k].lo = number(r["lo"], path + ".lo");
    ranges.range[k].hi = number(r["hi"], path + ".hi");
    const std::string sc = text(r["scale"], path + ".scale");
    if (sc == "log") ranges.range[k].scale = GainScale::log;
    else if (sc == "linear") ranges.range[k].scale = GainScale::linear;
    else fail(path + ".scale", "must be \"log\" or \"linear\", found \"" + sc + "\"");
    const double v = number(bg[name], "base_gains." + name);
    if (!(v > 0.0)) fail("base_gains." + name, "must be > 0 (Hurwitz surfaces, positive eps/phi)");
    set_gain_value(base, k, v);
  }
  {
    const auto p = ranges.validate();
    if (!p.empty()) fail(p.front().key, p.front().why + " (" + p.front().value + ")");
  }

  Network net(cfg);
  Eigen::VectorXd theta(net.n_parameters());
  const json& an = j["antecedents"];
  const json& co = j["consequents"];
  require_object(an, "antecedents");
  require_object(co, "consequents");
  check_keys(an, "antecedents", {"c1", "c2", "sigma"});
  check_keys(co, "consequents", {"cw1", "cw2", "sigma_w"});
  auto put = [&](ParamKind kind, const Eigen::MatrixXd& mat) {
    theta.segment(net.param_offset(kind), net.param_count(kind)) = mat.reshaped();
  };
  put(ParamKind::c1, matrix(an["c1"], "antecedents.c1", n_in, m));
  put(ParamKind::c2, matrix(an["c2"], "antecedents.c2", n_in, m));
  put(ParamKind::sigma, matrix(an["sigma"], "antecedents.sigma", n_in, m));
  put(ParamKind::cw1, matrix(co["cw1"], "consequents.cw1", m, K));
  put(ParamKind::cw2, matrix(co["cw2"], "consequents.cw2", m, K));
  put(ParamKind::sigma_w, matrix(co["sigma_w"], "consequents.sigma_w", m, K));
  {
    const auto p = net.check_parameters(theta);
    if (!p.empty()) fail(p.front().key, p.front().why + " (found " + p.front().value + ")");
  }
  net.set_parameters(theta);
  return WeightsFile{std::move(net), ranges, base};
}

void save_weights(const std::string& path, const Network& net, const GainRanges& ranges, const hil::Gains& base) {
  const std::string text_out = weights_to_json(net, ranges, base);
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  if (!f) throw std::invalid_argument("fuzzy weights: cannot open '" + path + "' for writing");
  f << text_out;
  f.flush();
  if (!f) throw std::invalid_argument("fuzzy weights: failed writing '" + path + "'");
}

WeightsFile load_weights(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw std::invalid_argument("fuzzy weights: cannot open '" + path + "' for reading");
  std::ostringstream ss;
  ss << f.rdbuf();
  try {
    return weights_from_json(ss.str());
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string(e.what()) + " (file '" + path + "')");
  }
}

}  // namespace hil::fuzzy
