#include "hil/config/scenario.h"

#include <cctype>
#include <cmath>
#include <filesystem>
#include <limits>
#include <sstream>

#include "hil/config/yaml_reader.h"
#include "hil/control/gains.h"

namespace hil::config {
namespace {

namespace fs = std::filesystem;

std::string resolve(const std::string& base_dir, const std::string& path) {
  if (path.empty() || fs::path(path).is_absolute() || base_dir.empty()) return path;
  return (fs::path(base_dir) / path).lexically_normal().string();
}

void read_vehicle(const Section& s, model::VehicleParams& v) {
  v.m_s_kg = s.get_double("m_s", v.m_s_kg);
  v.b_s_nspm = s.get_double("b_s", v.b_s_nspm);
  v.k_s_npm = s.get_double("k_s", v.k_s_npm);
  v.m_u_kg = s.get_double("m_u", v.m_u_kg);
  v.b_t_nspm = s.get_double("b_t", v.b_t_nspm);
  v.k_t_npm = s.get_double("k_t", v.k_t_npm);
  v.g_mps2 = s.get_double("g", v.g_mps2);
}

void read_actuator(const Section& s, model::ActuatorParams& a) {
  a.beta_per_s = s.get_double("beta", a.beta_per_s);
  a.A_p_m2 = s.get_double("A_p", a.A_p_m2);
  a.tau_s = s.get_double("tau", a.tau_s);
  a.alpha_npm5 = s.get_double("alpha", a.alpha_npm5);
  a.P_s_pa = s.get_double("P_s", a.P_s_pa);
  a.gamma = s.get_double("gamma", a.gamma);
  // The valve's size: either its datasheet rating (valve.rated_flow_lpm at
  // valve.rated_drop_bar) or its stroke, never both (one source of truth).
  const Section valve = s.child("valve");
  if (valve.has("rated_flow_lpm") || valve.has("rated_drop_bar")) {
    model::ValveRating r = model::kDefaultValve;
    r.rated_flow_lpm = valve.get_double("rated_flow_lpm", r.rated_flow_lpm);
    r.rated_drop_bar = valve.get_double("rated_drop_bar", r.rated_drop_bar);
    if (!(std::isfinite(r.rated_flow_lpm) && r.rated_flow_lpm > 0.0 && r.rated_flow_lpm <= 10000.0)) {
      valve.add_problem("rated_flow_lpm", std::to_string(r.rated_flow_lpm), "must be in (0, 10000] L/min");
    } else if (!(std::isfinite(r.rated_drop_bar) && r.rated_drop_bar > 0.0 && r.rated_drop_bar <= 1000.0)) {
      valve.add_problem("rated_drop_bar", std::to_string(r.rated_drop_bar), "must be in (0, 1000] bar");
    } else if (s.has("spool_stroke")) {
      s.add_problem("spool_stroke", "", "the valve's size is given twice: set valve.rated_flow_lpm or spool_stroke, not both");
    } else {
      a.spool_stroke_m = model::valve_stroke_for_rating_m(r, a.gamma, a.alpha_npm5);
    }
  }
  a.spool_stroke_m = s.get_double("spool_stroke", a.spool_stroke_m);
  a.backlash_enabled = s.get_bool("backlash", a.backlash_enabled);
  a.backlash_half_width_m = s.get_double("backlash_half_width", a.backlash_half_width_m);
}

void read_bypass(const Section& s, model::BypassParams& b) {
  b.enabled = s.get_bool("enabled", b.enabled);
  b.rated_flow_lpm = s.get_double("rated_flow_lpm", b.rated_flow_lpm);
  b.rated_drop_bar = s.get_double("rated_drop_bar", b.rated_drop_bar);
  b.transition_bar = s.get_double("transition_bar", b.transition_bar);
  b.time_constant_s = s.get_double("time_constant_s", b.time_constant_s);
  b.seat_opening = s.get_double("seat_opening", b.seat_opening);
  b.blow_off = s.get_bool("blow_off", b.blow_off);
  b.crack_ratio = s.get_double("crack_ratio", b.crack_ratio);
}

void read_sensors(const Section& s, model::SensorParams& p) {
  p.seed = s.get_u64("seed", p.seed);
  for (std::size_t i = 0; i < kSensorChannelCount; ++i) {
    const Section c = s.child(model::channel_name(static_cast<SensorChannel>(i)));
    p.channels[i].gain = c.get_double("gain", p.channels[i].gain);
    p.channels[i].offset = c.get_double("offset", p.channels[i].offset);
    p.channels[i].noise_std = c.get_double("noise_std", p.channels[i].noise_std);
  }
}

/// `faults:` (issue 17): each item a sensor fault (model::SensorFault, on a
/// channel) or an actuator fault (model::ActuatorFault), by its kind.
void read_faults(const Section& top, Scenario& sc) {
  std::vector<std::string> kinds;
  for (std::size_t i = 0; i < model::kSensorFaultKindCount; ++i) {
    kinds.emplace_back(model::to_string(static_cast<model::SensorFaultKind>(i)));
  }
  for (std::size_t i = 0; i < model::kActuatorFaultKindCount; ++i) {
    kinds.emplace_back(model::to_string(static_cast<model::ActuatorFaultKind>(i)));
  }
  std::vector<std::string> channels;
  for (std::size_t i = 0; i < kSensorChannelCount; ++i) channels.emplace_back(model::channel_name(static_cast<SensorChannel>(i)));
  std::uint32_t item = 0;
  for (const Section& f : top.items("faults")) {
    ++item;
    if (!f.has("kind")) f.add_problem("kind", "(absent)", "is required: one of the fault kinds");
    const std::string kind = f.get_choice("kind", "offset", kinds);
    // A key a kind needs is required (a gain fault without its value would
    // zero the channel), and one it does not use is an error, not ignored.
    auto value_rule = [&](bool wants_value) {
      if (wants_value && !f.has("value")) f.add_problem("value", "(absent)", "is required by a " + kind + " fault");
      if (!wants_value && f.has("value")) f.add_problem("value", "", "a " + kind + " fault takes no value");
    };
    if (const auto ak = model::actuator_fault_kind(kind)) {
      model::ActuatorFault fault;
      fault.kind = *ak;
      if (f.has("channel")) f.add_problem("channel", "", "a " + kind + " fault acts on the actuator, not on a sensor channel");
      if (f.has("period_s")) f.add_problem("period_s", "", "only a spikes fault has a period");
      fault.start_s = f.get_double("start_s", fault.start_s);
      fault.duration_s = f.get_double("duration_s", fault.duration_s);
      fault.value = f.get_double("value", fault.value);
      value_rule(fault.kind != model::ActuatorFaultKind::spool_stuck);
      sc.actuator_faults.push_back(fault);
      sc.actuator_fault_items.push_back(item - 1);
      continue;
    }
    model::SensorFault fault;
    if (!f.has("channel")) f.add_problem("channel", "(absent)", "is required: the sensor channel");
    const std::string channel = f.get_choice("channel", "body_accel", channels);
    fault.kind = model::sensor_fault_kind(kind).value_or(model::SensorFaultKind::offset);
    for (std::size_t i = 0; i < kSensorChannelCount; ++i) {
      if (channels[i] == channel) fault.channel = static_cast<SensorChannel>(i);
    }
    fault.start_s = f.get_double("start_s", fault.start_s);
    fault.duration_s = f.get_double("duration_s", fault.duration_s);
    fault.value = f.get_double("value", fault.value);
    fault.period_s = f.get_double("period_s", fault.period_s);
    using K = model::SensorFaultKind;
    value_rule(fault.kind != K::stuck && fault.kind != K::non_finite);
    const bool wants_period = fault.kind == K::spikes;
    if (wants_period && !f.has("period_s")) f.add_problem("period_s", "(absent)", "is required by a spikes fault");
    if (!wants_period && f.has("period_s")) f.add_problem("period_s", "", "only a spikes fault has a period");
    sc.sensor_faults.push_back(fault);
    sc.sensor_fault_items.push_back(item - 1);
  }
}

void read_ingest(const Section& s, ingest::IngestParams& p) {
  const std::string v = s.get_choice("velocity_source", "measured", {"measured", "estimated"});
  p.velocity_source = v == "estimated" ? ingest::VelocitySource::estimated : ingest::VelocitySource::measured;
  p.tracker_alpha = s.get_double("tracker_alpha", p.tracker_alpha);
  p.tracker_beta = s.get_double("tracker_beta", p.tracker_beta);
  const Section r = s.child("ranges");
  for (std::size_t i = 0; i < kSensorChannelCount; ++i) {
    const Section c = r.child(model::channel_name(static_cast<SensorChannel>(i)));
    p.ranges[i].min = c.get_double("min", p.ranges[i].min);
    p.ranges[i].max = c.get_double("max", p.ranges[i].max);
  }
  const Section k = s.child("checks");
  // A count read as an int: a negative one is named, not wrapped round.
  const auto get_count = [](const Section& sec, const std::string& key, std::uint32_t fallback) {
    const int n = sec.get_int(key, static_cast<int>(fallback));
    if (n < 0) sec.add_problem(key, std::to_string(n), "must be >= 0");
    return static_cast<std::uint32_t>(std::max(n, 0));
  };
  for (std::size_t i = 0; i < kSensorChannelCount; ++i) {
    const Section c = k.child(model::channel_name(static_cast<SensorChannel>(i)));
    ingest::ChannelChecks& cc = p.checks.channels[i];
    cc.max_rate = c.get_double("max_rate", cc.max_rate);
    cc.stuck_band = c.get_double("stuck_band", cc.stuck_band);
    cc.stuck_samples = get_count(c, "stuck_samples", cc.stuck_samples);
  }
  p.checks.velocity_mismatch_mps = k.get_double("velocity_mismatch_mps", p.checks.velocity_mismatch_mps);
  p.checks.mismatch_samples = get_count(k, "mismatch_samples", p.checks.mismatch_samples);
  p.checks.detect_gaps = k.get_bool("detect_gaps", p.checks.detect_gaps);
}

void read_road(const Section& s, const std::string& base_dir, road::RoadParams& p, YamlReader& reader) {
  const std::string type = s.get_string("type", std::string(road::to_string(p.type)));
  try {
    road::set_road_param(p, "road.type", type);
  } catch (const std::invalid_argument& e) {
    s.add_problem("type", type, e.what());
    return;
  }
  for (const std::string& key : s.keys()) {
    if (key == "type" || key == "filter") continue;
    const YAML::Node n = s.node()[key];
    s.accept(key);
    if (!n.IsScalar()) {
      s.add_problem(key, "{map}", "must be a single value");
      continue;
    }
    std::string value = n.Scalar();
    if (key == "file") value = resolve(base_dir, value);
    try {
      road::set_road_param(p, "road." + key, value);
    } catch (const std::invalid_argument& e) {
      s.add_problem(key, value, e.what());
    }
  }
  (void)reader;
}

void read_road_filter(const Section& s, model::RoadFilterParams& f) {
  f.enabled = s.get_bool("enabled", f.enabled);
  f.cutoff_hz = s.get_double("cutoff_hz", f.cutoff_hz);
}

void read_gains(const Section& s, Gains& g) {
  g.lambda1 = s.get_double("lambda1", g.lambda1);
  g.lambda2 = s.get_double("lambda2", g.lambda2);
  g.lambda3 = s.get_double("lambda3", g.lambda3);
  g.lambda4 = s.get_double("lambda4", g.lambda4);
  g.lambda5 = s.get_double("lambda5", g.lambda5);
  g.eps_force = s.get_double("eps_force", g.eps_force);
  g.phi_force = s.get_double("phi_force", g.phi_force);
  g.eps_valve = s.get_double("eps_valve", g.eps_valve);
  g.phi_valve = s.get_double("phi_valve", g.phi_valve);
}

void read_controller(const Section& s, const std::string& base_dir, ControllerConfig& c) {
  const std::string mode =
      s.get_choice("mode", "passive", {"passive", "open_loop", "fixed", "type1", "type2"});
  if (mode == "passive") c.mode = ControllerMode::passive;
  if (mode == "open_loop") c.mode = ControllerMode::open_loop;
  if (mode == "fixed") c.mode = ControllerMode::fixed;
  if (mode == "type1") c.mode = ControllerMode::type1;
  if (mode == "type2") c.mode = ControllerMode::type2;

  c.gains_preset = s.get_string("gains_preset", c.gains_preset);
  c.gains = c.gains_preset == "paper" ? control::paper_initial_gains() : control::recommended_fixed_gains();
  if (c.gains_preset != "paper" && c.gains_preset != "recommended") {
    const std::string file = find_gains_preset(c.gains_preset, base_dir);
    if (file.empty()) {
      s.add_problem("gains_preset", c.gains_preset,
                    "unknown preset: paper | recommended | a name with a file <scenario dir>/../gains/<name>.yaml "
                    "or configs/gains/<name>.yaml");
    } else {
      try {
        c.gains = load_gains_file(file, c.gains);
      } catch (const std::exception& e) {
        s.add_problem("gains_preset", c.gains_preset, e.what());
      }
    }
  }
  c.gains_file = resolve(base_dir, s.get_string("gains_file", c.gains_file));
  if (!c.gains_file.empty()) {
    try {
      c.gains = load_gains_file(c.gains_file, c.gains);
    } catch (const std::exception& e) {
      s.add_problem("gains_file", c.gains_file, e.what());
    }
  }
  read_gains(s.child("gains"), c.gains);

  const std::string accel = s.get_choice("wheel_accel_source", "measured", {"measured", "model"});
  const auto source = control::parse_wheel_accel_source(accel);
  c.control.force.wheel_accel_source = source;
  c.control.valve.wheel_accel_source = source;
  c.control.valve.law = control::parse_valve_law(s.get_choice("valve_law", "dynamic", {"dynamic", "ordinary"}));

  const Section f = s.child("force_loop");
  c.control.force.f_dis_bound_mps2 = f.get_double("f_dis_bound_mps2", c.control.force.f_dis_bound_mps2);
  c.control.force.midpoint_correction = f.get_bool("midpoint_correction", c.control.force.midpoint_correction);
  const Section ref = f.child("reference");
  c.control.force.reference.mode = control::parse_reference_mode(
      ref.get_choice("mode", std::string(control::to_string(c.control.force.reference.mode)), {"paper", "road_following"}));
  c.control.force.reference.corner_hz = ref.get_double("corner_hz", c.control.force.reference.corner_hz);
  const Section aw = f.child("anti_windup");
  auto& a = c.control.force.anti_windup;
  a.force_limit_margin = aw.get_double("force_limit_margin", a.force_limit_margin);
  a.back_calculation = aw.get_bool("back_calculation", a.back_calculation);
  a.back_calc_threshold_n = aw.get_double("back_calc_threshold_n", a.back_calc_threshold_n);
  a.back_calc_time_s = aw.get_double("back_calc_time_s", a.back_calc_time_s);

  const Section v = s.child("valve_loop");
  auto& vl = c.control.valve;
  vl.min_pressure_drop_pa = v.get_double("min_pressure_drop_pa", vl.min_pressure_drop_pa);
  // Unset: the valve's own stroke (derive_controller_model).
  vl.i_sv_limit_m = v.get_double("i_sv_limit_m", std::numeric_limits<double>::infinity());
  vl.deadband_crossing_time_s = v.get_double("deadband_crossing_time_s", vl.deadband_crossing_time_s);
  vl.deadband_rate_band_mps = v.get_double("deadband_rate_band_mps", vl.deadband_rate_band_mps);
  vl.ordinary_phi_nps = v.get_double("ordinary_phi_nps", vl.ordinary_phi_nps);
  vl.predict_mechanics = v.get_bool("predict_mechanics", vl.predict_mechanics);
  vl.reaching_rate_per_s = v.get_double("reaching_rate_per_s", vl.reaching_rate_per_s);
  vl.disturbance_gain = v.get_double("disturbance_gain", vl.disturbance_gain);
  vl.spool_adaptation_memory_s = v.get_double("spool_adaptation_memory_s", vl.spool_adaptation_memory_s);
  vl.spool_adaptation_min_step_m = v.get_double("spool_adaptation_min_step_m", vl.spool_adaptation_min_step_m);
  const Section bl = v.child("blend");
  vl.blend.enabled = bl.get_bool("enabled", vl.blend.enabled);
  vl.blend.open_above = bl.get_double("open_above", vl.blend.open_above);
  vl.blend.close_below = bl.get_double("close_below", vl.blend.close_below);
  vl.blend.open_after_periods = bl.get_int("open_after_periods", vl.blend.open_after_periods);
  vl.blend.min_open_s = bl.get_double("min_open_s", vl.blend.min_open_s);
  vl.blend.open_time_s = bl.get_double("open_time_s", vl.blend.open_time_s);
  vl.blend.close_time_s = bl.get_double("close_time_s", vl.blend.close_time_s);
  vl.blend.horizon_s = bl.get_double("horizon_s", vl.blend.horizon_s);
  vl.blend.relief_ratio = bl.get_double("relief_ratio", vl.blend.relief_ratio);
  vl.blend.error_open_n = bl.get_double("error_open_n", vl.blend.error_open_n);
  vl.blend.force_tolerance_n = bl.get_double("force_tolerance_n", vl.blend.force_tolerance_n);

  const Section me = s.child("model_error");
  c.model_error.m_s = me.get_double("m_s", c.model_error.m_s);
  c.model_error.k_s = me.get_double("k_s", c.model_error.k_s);
  c.model_error.tau = me.get_double("tau", c.model_error.tau);

  const Section ol = s.child("open_loop");
  c.open_loop.file = resolve(base_dir, ol.get_string("file", c.open_loop.file));

  const Section t = s.child("tuner");
  c.tuner.weights = t.get_string("weights", c.tuner.weights);
  c.tuner.online = t.get_bool("online", c.tuner.online);
  c.tuner.learning_rate = t.get_double("learning_rate", c.tuner.learning_rate);
  c.tuner.max_step = t.get_double("max_step", c.tuner.max_step);
  c.tuner.update_every = t.get_int("update_every", c.tuner.update_every);
}

/// The controllers' own model: the plant's parameters times the model-error factors.
void derive_controller_model(Scenario& sc) {
  auto& c = sc.controller;
  model::VehicleParams v = sc.plant.vehicle;
  v.m_s_kg *= c.model_error.m_s;
  v.k_s_npm *= c.model_error.k_s;
  model::ActuatorParams a = sc.plant.actuator;
  a.tau_s *= c.model_error.tau;
  c.control.force.vehicle = v;
  c.control.force.actuator = a;
  c.control.valve.vehicle = v;
  c.control.valve.actuator = a;
  c.control.valve.bypass = sc.plant.bypass;
  c.control.force.period_s = sc.sim.period_s();
  c.control.valve.period_s = sc.sim.period_s();
  // The command range cannot exceed the valve's stroke (and is the stroke unless set).
  c.control.valve.i_sv_limit_m = std::min(c.control.valve.i_sv_limit_m, a.spool_stroke_m);
}

}  // namespace

Gains load_gains_file(const std::string& path, const Gains& base) {
  YAML::Node root = load_yaml_file(path);
  YamlReader reader(root, path);
  Section top = reader.root();
  for (const char* key : {"name", "description", "tuned_on", "command", "metrics"}) top.accept(key);
  Gains g = base;
  if (!top.has("gains")) top.add_problem("gains", "", "a gains file needs a `gains:` block");
  read_gains(top.child("gains"), g);
  reader.add(control::validate_gains(g, "gains"));
  reader.finish();
  return g;
}

std::string find_gains_preset(const std::string& name, const std::string& scenario_dir) {
  if (name.empty()) return "";
  for (char ch : name) {
    if (!std::isalnum(static_cast<unsigned char>(ch)) && ch != '_' && ch != '-') return "";
  }
  std::vector<fs::path> candidates;
  if (!scenario_dir.empty()) candidates.push_back(fs::path(scenario_dir) / ".." / "gains" / (name + ".yaml"));
  candidates.push_back(fs::path("configs") / "gains" / (name + ".yaml"));
  for (const auto& c : candidates) {
    std::error_code ec;
    if (fs::is_regular_file(c, ec)) return c.lexically_normal().string();
  }
  return "";
}

const char* to_string(ControllerMode mode) {
  switch (mode) {
    case ControllerMode::passive: return "passive";
    case ControllerMode::open_loop: return "open_loop";
    case ControllerMode::fixed: return "fixed";
    case ControllerMode::type1: return "type1";
    case ControllerMode::type2: return "type2";
  }
  return "?";
}

Problems ModelErrorFactors::validate(const std::string& prefix) const {
  Problems p;
  require(p, std::isfinite(m_s) && m_s > 0.0, prefix + ".m_s", m_s, "factor must be finite and > 0");
  require(p, std::isfinite(k_s) && k_s > 0.0, prefix + ".k_s", k_s, "factor must be finite and > 0");
  require(p, std::isfinite(tau) && tau > 0.0, prefix + ".tau", tau, "factor must be finite and > 0");
  return p;
}

std::size_t SimParams::step_count() const {
  return static_cast<std::size_t>(std::llround(duration_s * rate_hz));
}

Problems SimParams::validate(const std::string& prefix) const {
  Problems p;
  require(p, std::isfinite(duration_s) && duration_s > 0.0 && duration_s <= 86400.0, "duration", duration_s,
          "must be in (0, 86400] s");
  require(p, std::isfinite(rate_hz) && rate_hz >= 1.0 && rate_hz <= 100000.0, prefix + ".rate_hz", rate_hz,
          "must be in [1, 100000] Hz");
  require(p, command_delay_steps >= 0 && command_delay_steps <= 100, prefix + ".command_delay_steps",
          command_delay_steps, "must be in [0, 100]");
  require(p, std::isfinite(progress_interval_s) && progress_interval_s >= 0.0, prefix + ".progress_interval_s",
          progress_interval_s, "must be >= 0 s");
  return p;
}

std::uint32_t Scenario::sensor_fault_item(std::size_t i) const noexcept {
  return i < sensor_fault_items.size() ? sensor_fault_items[i] : static_cast<std::uint32_t>(i);
}

std::uint32_t Scenario::actuator_fault_item(std::size_t i) const noexcept {
  return i < actuator_fault_items.size() ? actuator_fault_items[i]
                                         : static_cast<std::uint32_t>(sensor_faults.size() + i);
}

Problems Scenario::validate() const {
  Problems p = sim.validate();
  auto add = [&p](const Problems& more) { p.insert(p.end(), more.begin(), more.end()); };
  add(plant.validate());
  add(sensors.validate());
  std::vector<std::string> sensor_keys, actuator_keys;
  for (std::size_t i = 0; i < sensor_faults.size(); ++i) {
    sensor_keys.push_back("faults[" + std::to_string(sensor_fault_item(i)) + "]");
  }
  for (std::size_t i = 0; i < actuator_faults.size(); ++i) {
    actuator_keys.push_back("faults[" + std::to_string(actuator_fault_item(i)) + "]");
  }
  add(model::validate_sensor_faults(sensor_faults, sensor_keys));
  add(model::validate_actuator_faults(actuator_faults, plant, actuator_keys));
  const std::size_t fault_count = sensor_faults.size() + actuator_faults.size();
  require(p, fault_count <= kMaxFaults, "faults", static_cast<double>(fault_count),
          "has more than " + std::to_string(kMaxFaults) + " items (split the campaign into scenarios)");
  const auto check_start = [&](double start_s, const std::string& key) {
    require(p, !(start_s >= sim.duration_s), key + ".start_s", start_s,
            "starts after the run ends (duration " + std::to_string(sim.duration_s) + " s)");
  };
  for (std::size_t i = 0; i < sensor_faults.size(); ++i) check_start(sensor_faults[i].start_s, sensor_keys[i]);
  for (std::size_t i = 0; i < actuator_faults.size(); ++i) check_start(actuator_faults[i].start_s, actuator_keys[i]);
  add(ingest.validate());
  add(road.validate());
  add(controller.model_error.validate("controller.model_error"));
  if (controller.uses_cascade()) {
    add(control::validate_gains(controller.gains, "controller.gains"));
    Problems cp = controller.control.validate();
    for (auto& q : cp) q.key = "controller." + q.key;
    add(cp);
  }
  if (controller.mode == ControllerMode::open_loop && controller.open_loop.file.empty()) {
    p.push_back({"controller.open_loop.file", "", "open_loop mode needs a CSV file of t,i_sv"});
  }
  if (controller.uses_tuner() && controller.tuner.weights.empty()) {
    p.push_back({"controller.tuner.weights", "", "type1/type2 modes need a weights file"});
  }
  if (controller.tuner.update_every < 1) {
    p.push_back({"controller.tuner.update_every", std::to_string(controller.tuner.update_every), "must be >= 1"});
  }
  const double h = plant.integrator.max_step_s;
  if (h > sim.period_s() * (1.0 + 1e-12)) {
    std::ostringstream v;
    v << h;
    p.push_back({"sim.plant_step", v.str(), "must not exceed the control period 1/sim.rate_hz"});
  }
  return p;
}

Scenario parse_scenario(const YAML::Node& root, const std::string& where, const std::string& base_dir) {
  YamlReader reader(root, where);
  Section top = reader.root();
  Scenario sc;
  sc.source = where;
  sc.name = top.get_string("name", fs::path(where).stem().string());
  sc.description = top.get_string("description", "");
  sc.sim.duration_s = top.get_double("duration", sc.sim.duration_s);
  const Section sim = top.child("sim");
  sc.sim.rate_hz = sim.get_double("rate_hz", sc.sim.rate_hz);
  sc.sim.command_delay_steps = sim.get_int("command_delay_steps", sc.sim.command_delay_steps);
  sc.sim.progress_interval_s = sim.get_double("progress_interval_s", sc.sim.progress_interval_s);
  sc.plant.integrator.max_step_s = sim.get_double("plant_step", sc.plant.integrator.max_step_s);

  read_vehicle(top.child("vehicle"), sc.plant.vehicle);
  read_actuator(top.child("actuator"), sc.plant.actuator);
  read_bypass(top.child("actuator").child("bypass"), sc.plant.bypass);
  const Section road = top.child("road");
  read_road(road, base_dir, sc.road, reader);
  read_road_filter(road.child("filter"), sc.plant.road_filter);
  read_sensors(top.child("sensors"), sc.sensors);
  read_faults(top, sc);
  read_ingest(top.child("ingest"), sc.ingest);
  read_controller(top.child("controller"), base_dir, sc.controller);

  sc.plant.actuator_active = sc.controller.mode != ControllerMode::passive;
  sc.ingest.calibration = sc.sensors;
  sc.ingest.sample_period_s = sc.sim.period_s();
  derive_controller_model(sc);
  reader.add(sc.validate());
  // Build the road once: a table file that is missing or malformed must stop
  // the load, not the run.
  if (sc.road.validate().empty()) {
    try {
      (void)road::make_road(sc.road);
    } catch (const std::invalid_argument& e) {
      top.child("road").add_problem("file", sc.road.table.file, e.what());
    }
  }
  reader.finish();
  return sc;
}

Scenario load_scenario(const std::string& path, const std::vector<std::string>& overrides) {
  YAML::Node root = load_yaml_file(path);
  for (const auto& o : overrides) apply_override(root, o);
  const std::string base = fs::path(path).parent_path().string();
  return parse_scenario(root, path, base);
}

}  // namespace hil::config
