#include "hil/sim/simulator.h"

#include <cmath>
#include <sstream>

namespace hil::sim {

metrics::MetricsParams metrics_params_for(const config::Scenario& sc) {
  metrics::MetricsParams p;
  p.sample_rate_hz = sc.sim.rate_hz;
  p.force_limit_n = sc.plant.actuator.force_limit_n();
  return p;
}

void add_row(metrics::RideMetrics& m, const run::RunRow& row, double static_tyre_load_n) {
  metrics::RideSample s;
  s.t_s = row.t_s;
  s.body_accel_mps2 = row.ddz_s_mps2;
  s.z_s_m = row.z_s_m;
  s.z_u_m = row.z_u_m;
  s.susp_travel_m = row.z_s_m - row.z_u_m;
  s.tyre_force_dyn_n = row.tyre_load_n;
  s.tyre_load_static_n = static_tyre_load_n;
  s.f_a_n = row.f_a_n;
  s.i_sv_m = row.i_sv_m;
  m.add(s);
}

const char* to_string(SimOutcome o) noexcept {
  switch (o) {
    case SimOutcome::completed: return "completed";
    case SimOutcome::interrupted: return "interrupted";
    case SimOutcome::diverged: return "diverged";
  }
  return "?";
}

Simulator::Simulator(const config::Scenario& scenario)
    : scenario_(scenario),
      plant_(scenario, SafeStateConfig{}),
      ingest_(scenario.ingest),
      stack_(scenario) {}

SimResult Simulator::run(const RowSink& sink, const Progress& progress, StopCheck stop) {
  SimResult r;
  const auto wall_start = std::chrono::steady_clock::now();
  const config::SimParams& sim = scenario_.sim;
  const double dt = sim.period_s();
  const std::size_t n = sim.step_count();
  plant_.reset();
  ingest_.reset();
  stack_.reset();
  metrics::RideMetrics metrics(metrics_params_for(scenario_));
  const double static_load = scenario_.plant.vehicle.static_tyre_load_n();

  // Commands in flight when the scenario models a computation delay.
  struct Applied {
    double i_sv_m, bypass_cmd;
  };
  std::deque<Applied> pending(static_cast<std::size_t>(sim.command_delay_steps), Applied{0.0, 0.0});
  auto last_progress = wall_start;
  const auto progress_every = std::chrono::duration<double>(sim.progress_interval_s);

  std::size_t k = 0;
  for (; k < n; ++k) {
    if (stop != nullptr && stop()) {
      r.outcome = SimOutcome::interrupted;
      break;
    }
    // Time from the step index, never accumulated: identical in every process.
    const double t = static_cast<double>(k) * dt;
    const FrameStamp stamp{k, static_cast<std::int64_t>(std::llround(t * 1e9))};
    PlantTruth truth;
    SensorFrame frame;
    plant_.sample(k, stamp.frame_stamp_ns, truth, frame);
    const PlantState state = ingest_.process(frame);
    const ControlOutput out = stack_.step(state);

    Applied applied{out.command.i_sv_m, out.command.bypass_cmd};
    if (!pending.empty()) {
      pending.push_back(applied);
      applied = pending.front();
      pending.pop_front();
    }
    const run::RunRow row = run::make_row(truth, state, out.demand, out.command, out.gains_used);
    add_row(metrics, row, static_load);
    if (sink) sink(row);
    // Every command is fresh here (the safe state cannot engage): the same
    // step as the plant service's in a lockstep rig.
    plant_.advance(true, applied.i_sv_m, applied.bypass_cmd);
    if (const Eigen::Index bad = plant_.non_finite_component(); bad >= 0) [[unlikely]] {
      r.outcome = SimOutcome::diverged;
      std::ostringstream os;
      os.precision(9);
      os << "plant state diverged at step " << k + 1 << " (t = " << static_cast<double>(k + 1) * dt
         << " s): " << model::plant_state_name(bad) << " = " << plant_.stepping_plant().state()[bad] << " (after applying i_sv = "
         << applied.i_sv_m << " m over step " << k << "; rows 0.." << k << " are finite)";
      r.error = os.str();
      ++k;  // row k was handed on
      break;
    }

    if (progress && sim.progress_interval_s > 0.0) {
      const auto now = std::chrono::steady_clock::now();
      if (now - last_progress >= progress_every) {
        last_progress = now;
        progress(t, static_cast<double>(k + 1) / static_cast<double>(n));
      }
    }
  }

  r.steps = k;
  r.steps_expected = n;
  r.sim_time_s = static_cast<double>(k) * dt;
  r.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  r.metrics = metrics.summary();
  r.rejected_frames = ingest_.counters().rejected_frames;
  r.rejected_gains = stack_.guard() ? stack_.guard()->rejected_count() : 0;
  return r;
}

}  // namespace hil::sim
