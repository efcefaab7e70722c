#pragma once
/// @file tune.h
/// `hil tune`: the cost of a fixed gain set on a road class, the optimiser's
/// parametrisation, the ideal-actuator bound and the feasibility figures.
///
/// Cost of a gain set g on scenarios i = 1..N (each normalised by its passive run):
///   J(g) = (1/N) Σ_i [ ½ (Wk_i/Wk_i,p + a_i/a_i,p)
///                      + w_limit · t_limit,i / T_i
///                      + w_travel · max(0, travel_i/travel_max − 1)
///                      + w_zs · max(0, peak|z_s|_i/z_s_max − 1) ]
/// a = RMS body acceleration, Wk = its ISO 2631-1 weighted RMS, t_limit the
/// time at the force limit. A run that throws or returns a non-finite figure
/// costs `failure_cost`. The optimiser works on x = ln(g) (every candidate is
/// positive, so Hurwitz and ε, φ > 0 hold by construction).

#include <cstdint>
#include <string>
#include <vector>

#include "hil/config/scenario.h"
#include "hil/core/signals.h"
#include "hil/metrics/ride_metrics.h"
#include "hil/tune/nelder_mead.h"

namespace hil::tune {

struct CostWeights {
  double limit = 5.0;
  double travel = 10.0;
  double travel_max_m = 0.10;
  double zs = 10.0;
  double zs_max_m = 0.10;
  double failure_cost = 1.0e3;
};

/// Figures of one run, beyond RideSummary.
struct RunFigures {
  metrics::RideSummary summary;
  double frac_isv_limited = 0.0;     ///< fraction of steps with i_sv clipped
  double frac_fd_saturated = 0.0;    ///< fraction of steps with the f_d clamp active
  double frac_over_flow = 0.0;       ///< fraction of steps with |ż_s − ż_u| > v_flow_max
  double rms_susp_vel_mps = 0.0;
  double max_susp_vel_mps = 0.0;
  double rms_force_error_n = 0.0;    ///< RMS(f_a − f_d)
  bool ok = true;                    ///< no exception, every figure finite
  std::string error;
};

/// Piston speed the valve passes at full stroke with f_a = 0:
/// v = γ x_max sqrt(P_s) / (α A_p) [m/s] (≈ 0.33 m/s for Table 1).
double valve_flow_speed_limit(const model::ActuatorParams& a);

/// Runs one scenario in-process (hil::sim::Simulator) and collects the figures.
RunFigures run_figures(const config::Scenario& scenario);

/// The same scenario with an IDEAL actuator f_a = f_d (ramp over each period) and
/// the force loop alone, integrated by a local RK4 with the road (and, if enabled,
/// the tyre filter) of the scenario: the bound the cascade cannot beat.
RunFigures ideal_actuator_figures(const config::Scenario& scenario);

/// The tuned gain fields, by name (gain_field_name()).
std::vector<std::string> all_gain_names();
Point to_point(const Gains& g, const std::vector<std::string>& names);             ///< ln of the fields
Gains from_point(const Point& x, const std::vector<std::string>& names, Gains base); ///< exp into the fields

/// Cost of one scenario's figures against its passive reference.
double scenario_cost(const RunFigures& run, const RunFigures& passive, const CostWeights& w);

/// Evaluates `points` × `scenarios` on `threads` threads (results in point order).
/// Each point's cost is the mean of its scenario costs.
std::vector<double> batch_cost(const std::vector<Point>& points, const std::vector<std::string>& names,
                               const Gains& base, const std::vector<config::Scenario>& scenarios,
                               const std::vector<RunFigures>& passive, const CostWeights& w, int threads);

/// A gains file for configs/gains/ (load with config::load_gains_file).
std::string gains_yaml(const std::string& name, const std::string& description,
                       const std::vector<std::string>& tuned_on, const std::string& command, const Gains& g,
                       const std::string& metrics_block);

}  // namespace hil::tune
