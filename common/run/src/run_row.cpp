#include "hil/run/run_row.h"

namespace hil::run {

std::array<double, kRunColumnCount> row_values(const RunRow& r) {
  return {r.t_s, r.z_r_m, r.z_s_m, r.dz_s_mps, r.ddz_s_mps2, r.z_u_m, r.dz_u_mps, r.ddz_u_mps2,
          r.f_a_n, r.f_d_n, r.x_sp_m, r.i_sv_m, r.s, r.s_f, r.lambda1, r.lambda2, r.lambda3,
          r.lambda4, r.lambda5, r.dz_r_mps, r.df_d_nps, r.ddf_d_nps2, r.x_v_m, r.tyre_load_n,
          r.state_valid, r.f_d_saturated, r.i_sv_limited, r.safe_state, r.bypass_cmd, r.bypass,
          r.faults};
}

RunRow make_row(const PlantTruth& truth, const PlantState& state, const ForceDemand& demand,
                const ValveCommand& command, const Gains& gains) {
  RunRow r;
  r.t_s = truth.t_s;
  r.z_r_m = truth.z_r_m;
  r.z_s_m = truth.z_s_m;
  r.dz_s_mps = truth.dz_s_mps;
  r.ddz_s_mps2 = truth.ddz_s_mps2;
  r.z_u_m = truth.z_u_m;
  r.dz_u_mps = truth.dz_u_mps;
  r.ddz_u_mps2 = truth.ddz_u_mps2;
  r.f_a_n = truth.f_a_n;
  r.f_d_n = demand.f_d_n;
  r.x_sp_m = truth.x_sp_m;
  r.i_sv_m = command.i_sv_m;
  r.s = demand.s;
  r.s_f = command.s_f_nps;
  r.lambda1 = gains.lambda1;
  r.lambda2 = gains.lambda2;
  r.lambda3 = gains.lambda3;
  r.lambda4 = gains.lambda4;
  r.lambda5 = gains.lambda5;
  r.dz_r_mps = truth.dz_r_mps;
  r.df_d_nps = demand.df_d_nps;
  r.ddf_d_nps2 = demand.ddf_d_nps2;
  r.x_v_m = truth.x_v_m;
  r.tyre_load_n = truth.tyre_load_n;
  r.state_valid = state.valid ? 1.0 : 0.0;
  r.f_d_saturated = demand.saturated ? 1.0 : 0.0;
  r.i_sv_limited = command.limited ? 1.0 : 0.0;
  r.bypass_cmd = command.bypass_cmd;
  r.bypass = truth.bypass_opening;
  r.faults = static_cast<double>(truth.faults_active);  // exact: at most 32 items (Scenario::kMaxFaults)
  return r;
}

}  // namespace hil::run
