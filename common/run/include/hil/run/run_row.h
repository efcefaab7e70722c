#pragma once
/// @file run_row.h
/// One row of a run: everything known at control step k, the same whether it
/// comes from `hil sim`, from a rig (`hil launch --out`) or from a recorded
/// session (`hil bag export`). Columns not meaningful in a mode are 0.

#include <array>
#include <string_view>

#include "hil/core/signals.h"

namespace hil::run {

struct RunRow {
  double t_s = 0.0;
  double z_r_m = 0.0;
  double z_s_m = 0.0;
  double dz_s_mps = 0.0;
  double ddz_s_mps2 = 0.0;
  double z_u_m = 0.0;
  double dz_u_mps = 0.0;
  double ddz_u_mps2 = 0.0;
  double f_a_n = 0.0;
  double f_d_n = 0.0;
  double x_sp_m = 0.0;
  double i_sv_m = 0.0;
  double s = 0.0;
  double s_f = 0.0;
  double lambda1 = 0.0;
  double lambda2 = 0.0;
  double lambda3 = 0.0;
  double lambda4 = 0.0;
  double lambda5 = 0.0;
  // Beyond the design's minimum header:
  double dz_r_mps = 0.0;
  double df_d_nps = 0.0;
  double ddf_d_nps2 = 0.0;
  double x_v_m = 0.0;
  double tyre_load_n = 0.0;
  double state_valid = 1.0;   ///< ingest accepted the frame (1) or held (0)
  double f_d_saturated = 0.0; ///< force-loop anti-windup active
  double i_sv_limited = 0.0;  ///< valve command clipped
  double safe_state = 0.0;    ///< plant in its safe state (rig only)
  double bypass_cmd = 0.0;    ///< bypass opening commanded (the blend)
  double bypass = 0.0;        ///< bypass opening in the plant
  double faults = 0.0;        ///< PlantTruth::faults_active: bit i = item i of the scenario's faults: acts
};

inline constexpr std::size_t kRunColumnCount = 31;

/// Column names, in CSV order (the first 19 are the design's header).
inline constexpr std::array<std::string_view, kRunColumnCount> kRunColumns = {
    "t", "z_r", "z_s", "dz_s", "ddz_s", "z_u", "dz_u", "ddz_u", "f_a", "f_d", "x_sp", "i_sv",
    "s", "s_f", "lambda1", "lambda2", "lambda3", "lambda4", "lambda5",
    "dz_r", "df_d", "ddf_d", "x_v", "tyre_load", "state_valid", "f_d_saturated", "i_sv_limited",
    "safe_state", "bypass_cmd", "bypass", "faults"};

/// Values in column order.
std::array<double, kRunColumnCount> row_values(const RunRow& row);

/// Assembles a row from the step's pieces (truth at t_k, what the controllers
/// computed from frame k, the gains they used).
RunRow make_row(const PlantTruth& truth, const PlantState& state, const ForceDemand& demand,
                const ValveCommand& command, const Gains& gains);

}  // namespace hil::run
