#include "hil/tune/tune.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <numbers>
#include <sstream>
#include <thread>

#include "hil/control/force_loop.h"
#include "hil/control/gains.h"
#include "hil/road/road.h"
#include "hil/sim/simulator.h"

namespace hil::tune {
namespace {

double& field_ref(Gains& g, const std::string& name) {
  if (name == "lambda1") return g.lambda1;
  if (name == "lambda2") return g.lambda2;
  if (name == "lambda3") return g.lambda3;
  if (name == "lambda4") return g.lambda4;
  if (name == "lambda5") return g.lambda5;
  if (name == "eps_force") return g.eps_force;
  if (name == "phi_force") return g.phi_force;
  if (name == "eps_valve") return g.eps_valve;
  if (name == "phi_valve") return g.phi_valve;
  throw std::invalid_argument("unknown gain field '" + name + "' (lambda1..lambda5, eps_force, phi_force, eps_valve, phi_valve)");
}

bool finite_summary(const metrics::RideSummary& s) {
  return std::isfinite(s.rms_body_accel_mps2) && std::isfinite(s.rms_wk_body_accel_mps2) &&
         std::isfinite(s.peak_z_s_m) && std::isfinite(s.max_susp_travel_m) && std::isfinite(s.peak_f_a_n);
}

}  // namespace

double valve_flow_speed_limit(const model::ActuatorParams& a) {
  return a.gamma * a.spool_stroke_m * std::sqrt(a.P_s_pa) / (a.alpha_npm5 * a.A_p_m2);
}

std::vector<std::string> all_gain_names() {
  std::vector<std::string> n;
  for (std::size_t i = 0; i < control::kGainFieldCount; ++i) {
    n.emplace_back(control::gain_field_name(static_cast<control::GainField>(i)));
  }
  return n;
}

Point to_point(const Gains& g, const std::vector<std::string>& names) {
  Gains copy = g;
  Point x;
  for (const auto& n : names) x.push_back(std::log(field_ref(copy, n)));
  return x;
}

Gains from_point(const Point& x, const std::vector<std::string>& names, Gains base) {
  for (std::size_t i = 0; i < names.size() && i < x.size(); ++i) field_ref(base, names[i]) = std::exp(x[i]);
  return base;
}

RunFigures run_figures(const config::Scenario& scenario) {
  RunFigures f;
  try {
    sim::Simulator sim(scenario);
    const double vmax = valve_flow_speed_limit(scenario.plant.actuator);
    std::size_t n = 0, lim = 0, sat = 0, over = 0;
    double sv2 = 0.0, svmax = 0.0, fe2 = 0.0;
    const auto res = sim.run([&](const run::RunRow& r) {
      ++n;
      lim += r.i_sv_limited > 0.5 ? 1 : 0;
      sat += r.f_d_saturated > 0.5 ? 1 : 0;
      const double v = r.dz_s_mps - r.dz_u_mps;
      over += std::abs(v) > vmax ? 1 : 0;
      sv2 += v * v;
      svmax = std::max(svmax, std::abs(v));
      const double e = scenario.controller.uses_cascade() ? r.f_a_n - r.f_d_n : 0.0;
      fe2 += e * e;
    });
    f.summary = res.metrics;
    const double dn = std::max<double>(1.0, static_cast<double>(n));
    f.frac_isv_limited = static_cast<double>(lim) / dn;
    f.frac_fd_saturated = static_cast<double>(sat) / dn;
    f.frac_over_flow = static_cast<double>(over) / dn;
    f.rms_susp_vel_mps = std::sqrt(sv2 / dn);
    f.max_susp_vel_mps = svmax;
    f.rms_force_error_n = std::sqrt(fe2 / dn);
    f.ok = finite_summary(f.summary);
    if (!f.ok) f.error = "non-finite metrics";
  } catch (const std::exception& e) {
    f.ok = false;
    f.error = e.what();
  }
  return f;
}

RunFigures ideal_actuator_figures(const config::Scenario& sc) {
  RunFigures f;
  try {
    const auto road = road::make_road(sc.road);
    const model::VehicleParams& v = sc.plant.vehicle;
    const bool filt = sc.plant.road_filter.enabled;
    const double w = 2.0 * std::numbers::pi * sc.plant.road_filter.cutoff_hz;
    control::ForceLoop loop(sc.controller.control.force);
    loop.reset(0.0);
    metrics::RideMetrics m(sim::metrics_params_for(sc));
    using Y = std::array<double, 6>;  // z_s, ż_s, z_u, ż_u, z_rf, ż_rf
    Y y{};
    const double dt = sc.sim.period_s();
    const int sub = std::max(1, static_cast<int>(std::ceil(dt / sc.plant.integrator.max_step_s - 1e-9)));
    const double static_load = (v.m_s_kg + v.m_u_kg) * v.g_mps2;
    auto road_at = [&](const Y& s, double t) -> std::array<double, 2> {
      if (filt) return {s[4], s[5]};
      const auto p = road->sample(t);
      return {p.z_r_m, p.dz_r_mps};
    };
    auto deriv = [&](const Y& s, double t, double fa) {
      const auto r = road_at(s, t);
      const double f_susp = v.b_s_nspm * (s[1] - s[3]) + v.k_s_npm * (s[0] - s[2]);
      const double f_tyre = v.b_t_nspm * (r[1] - s[3]) + v.k_t_npm * (r[0] - s[2]);
      Y d{s[1], (-f_susp + fa) / v.m_s_kg, s[3], (f_susp - fa + f_tyre) / v.m_u_kg, 0.0, 0.0};
      if (filt) {
        const double zr = road->sample(t).z_r_m;
        d[4] = s[5];
        d[5] = w * w * (zr - s[4]) - 2.0 * w * s[5];
      }
      return d;
    };
    if (filt) y[4] = road->sample(0.0).z_r_m;
    const std::size_t steps = sc.sim.step_count();
    double fa = 0.0;
    for (std::size_t k = 0; k < steps; ++k) {
      const double t = static_cast<double>(k) * dt;
      const Y d = deriv(y, t, fa);
      PlantState st;
      st.stamp.frame_seq = k;
      st.t_s = t;
      st.z_s_m = y[0];
      st.dz_s_mps = y[1];
      st.ddz_s_mps2 = d[1];
      st.z_u_m = y[2];
      st.dz_u_mps = y[3];
      st.ddz_u_mps2 = d[3];
      st.f_a_n = fa;
      const ForceDemand dem = loop.update(st, sc.controller.gains);
      const auto r = road_at(y, t);
      metrics::RideSample rs;
      rs.t_s = t;
      rs.body_accel_mps2 = d[1];
      rs.z_s_m = y[0];
      rs.z_u_m = y[2];
      rs.susp_travel_m = y[0] - y[2];
      rs.tyre_force_dyn_n = v.b_t_nspm * (r[1] - y[3]) + v.k_t_npm * (r[0] - y[2]);
      rs.tyre_load_static_n = static_load;
      rs.f_a_n = dem.f_d_n;
      m.add(rs);
      if (dem.saturated) ++f.frac_fd_saturated;
      const double sv = y[1] - y[3];
      f.rms_susp_vel_mps += sv * sv;
      f.max_susp_vel_mps = std::max(f.max_susp_vel_mps, std::abs(sv));
      // f_a(t) = f_d[k] + (t − t_k) ḟ_d[k] over the period.
      const double h = dt / sub;
      for (int i = 0; i < sub; ++i) {
        const double t0 = t + h * i;
        auto fa_at = [&](double tt) { return dem.f_d_n + (tt - t) * dem.df_d_nps; };
        auto ax = [](const Y& a, double s, const Y& b) {
          Y o;
          for (std::size_t j = 0; j < 6; ++j) o[j] = a[j] + s * b[j];
          return o;
        };
        const Y k1 = deriv(y, t0, fa_at(t0));
        const Y k2 = deriv(ax(y, 0.5 * h, k1), t0 + 0.5 * h, fa_at(t0 + 0.5 * h));
        const Y k3 = deriv(ax(y, 0.5 * h, k2), t0 + 0.5 * h, fa_at(t0 + 0.5 * h));
        const Y k4 = deriv(ax(y, h, k3), t0 + h, fa_at(t0 + h));
        for (std::size_t j = 0; j < 6; ++j) y[j] += h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]);
      }
      fa = dem.f_d_n + dt * dem.df_d_nps;
    }
    f.summary = m.summary();
    const double dn = std::max<double>(1.0, static_cast<double>(steps));
    f.frac_fd_saturated /= dn;
    f.rms_susp_vel_mps = std::sqrt(f.rms_susp_vel_mps / dn);
    f.ok = finite_summary(f.summary);
  } catch (const std::exception& e) {
    f.ok = false;
    f.error = e.what();
  }
  return f;
}

double scenario_cost(const RunFigures& run, const RunFigures& passive, const CostWeights& w) {
  if (!run.ok) return w.failure_cost;
  const auto& s = run.summary;
  const auto& p = passive.summary;
  const double wk = p.rms_wk_body_accel_mps2 > 0 ? s.rms_wk_body_accel_mps2 / p.rms_wk_body_accel_mps2 : s.rms_wk_body_accel_mps2;
  const double raw = p.rms_body_accel_mps2 > 0 ? s.rms_body_accel_mps2 / p.rms_body_accel_mps2 : s.rms_body_accel_mps2;
  const double tlim = s.time_at_force_limit_s.value_or(0.0) / std::max(1e-9, s.duration_s);
  double j = 0.5 * (wk + raw) + w.limit * tlim + w.travel * std::max(0.0, s.max_susp_travel_m / w.travel_max_m - 1.0) +
             w.zs * std::max(0.0, s.peak_z_s_m / w.zs_max_m - 1.0);
  return std::isfinite(j) ? std::min(j, w.failure_cost) : w.failure_cost;
}

std::vector<double> batch_cost(const std::vector<Point>& points, const std::vector<std::string>& names,
                               const Gains& base, const std::vector<config::Scenario>& scenarios,
                               const std::vector<RunFigures>& passive, const CostWeights& w, int threads) {
  const std::size_t ns = scenarios.size();
  const std::size_t jobs = points.size() * ns;
  std::vector<double> cost(jobs, w.failure_cost);
  std::atomic<std::size_t> next{0};
  auto worker = [&] {
    for (std::size_t j = next++; j < jobs; j = next++) {
      const std::size_t pi = j / ns, si = j % ns;
      config::Scenario sc = scenarios[si];
      sc.controller.gains = from_point(points[pi], names, base);
      if (!control::check_gains(sc.controller.gains).ok()) continue;
      cost[j] = scenario_cost(run_figures(sc), passive[si], w);
    }
  };
  const int n_threads = std::max(1, std::min<int>(threads, static_cast<int>(jobs)));
  std::vector<std::thread> pool;
  for (int i = 1; i < n_threads; ++i) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  std::vector<double> out(points.size(), 0.0);
  for (std::size_t j = 0; j < jobs; ++j) out[j / ns] += cost[j] / static_cast<double>(ns);
  return out;
}

std::string gains_yaml(const std::string& name, const std::string& description,
                       const std::vector<std::string>& tuned_on, const std::string& command, const Gains& g,
                       const std::string& metrics_block) {
  std::ostringstream os;
  os.precision(6);
  os << "# Gain preset written by `hil tune` (tools/tune). Load it from a scenario with\n"
     << "#   controller: {mode: fixed, gains_preset: " << name << "}\n"
     << "# or controller.gains_file: <path>. `gains:` keys in the scenario still override.\n"
     << "name: " << name << "\n"
     << "description: \"" << description << "\"\n"
     << "tuned_on:\n";
  for (const auto& t : tuned_on) os << "  - \"" << t << "\"\n";
  os << "command: \"" << command << "\"\n"
     << "gains:\n"
     << "  lambda1: " << g.lambda1 << "\n"
     << "  lambda2: " << g.lambda2 << "\n"
     << "  lambda3: " << g.lambda3 << "\n"
     << "  eps_force: " << g.eps_force << "\n"
     << "  phi_force: " << g.phi_force << "\n"
     << "  lambda4: " << g.lambda4 << "\n"
     << "  lambda5: " << g.lambda5 << "\n"
     << "  eps_valve: " << g.eps_valve << "\n"
     << "  phi_valve: " << g.phi_valve << "\n";
  if (!metrics_block.empty()) os << "metrics:\n" << metrics_block;
  return os.str();
}

}  // namespace hil::tune
