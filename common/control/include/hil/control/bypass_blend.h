#pragma once
/// @file bypass_blend.h
/// Saturation-aware control: open the actuator's bypass (model/plant_params.h,
/// BypassParams) when the valve cannot give the force loop what it asks, and
/// close it again when it can — instead of driving the oil column into the
/// relief limit.
///
/// Utilisation of the valve, from measurements and the demand only (no plant
/// truth): eq. (4) solved for the flow that makes ḟ_a = ḟ_d,
///   Q_req = A_p (ż_s − ż_u) + (ḟ_d + β f_a)/(α A_p),
/// held over a horizon H (the bypass's own reaction time), against what the
/// valve can pass in that direction at the measured load over H. The spool is
/// not where it is commanded but lags by τ (eq. 3): driven from the measured
/// x_sp to the stroke σ x_max (σ = sgn Q_req) it opens as
///   x(t) = x_sp + (σ x_max − x_sp)(1 − e^{−t/τ}),
///   ∫₀ᴴ x dt = x_sp H + (σ x_max − x_sp)(H − τ (1 − e^{−H/τ})),
/// so the valve passes at most V_v = (γ/α) σ∫x dt sqrt(max(0, P_s − σ f_a/A_p))
/// (negative while the spool is still on the wrong side), and the oil column
/// can take V_tol = F_tol/(α A_p) of deficit before the force is F_tol off:
///   u = |Q_req| H / max(0⁺, V_v + V_tol).
/// u > 1: within H the force would leave the demand by more than F_tol even
/// with the valve driven flat out (the oil column turns the deficit into
/// force). The valve loop does not always drive it flat out, and at a road
/// jump the deficit has happened before the speed is measured, so two
/// measured symptoms of saturation count too, each scaled to 1 at its limit:
///   |f_a| / (relief_ratio P_s A_p)   the oil column pressed towards the blow-off,
///   |f_a − f_d| / error_open_n        the actuator not following,
/// and the index is U = max(u, those two). A demand held at the force limit
/// (ForceDemand::saturated, the force loop's anti-windup clamp) counts as U = ∞.
///
/// Blend, with hysteresis and rate limits so that it cannot chatter:
///   closed → opening  after open_after_periods consecutive periods with u > open_above;
///   opening → closing once u < close_below and the bypass has been commanded
///                     open for at least min_open_s;
///   closing → opening as from closed (a new excursion);
/// the command o_cmd ramps at 1/open_time_s while opening and 1/close_time_s
/// while closing (continuous, never a jump). So the blend never commands a
/// saturated valve (u > open_above) with a closed bypass for longer than
/// open_after_periods periods, and changes direction at most once per
/// min_open_s (tested).
///
/// The valve loop scales its spool command by (1 − o_cmd): with the bypass
/// fully open the spool is centred and no supply flow is wasted through it.
///
/// Pure value type: no allocation, no I/O.

#include <cstdint>
#include <string>

#include "hil/core/problems.h"
#include "hil/model/plant_params.h"

namespace hil::control {

struct BypassBlendParams {
  bool enabled = true;          ///< false: the bypass stays closed (o_cmd ≡ 0)
  double open_above = 1.0;      ///< u that opens, > close_below
  double close_below = 0.7;     ///< u below which it may close, in (0, open_above)
  int open_after_periods = 2;   ///< consecutive periods above open_above before opening, [1, 100]
  double min_open_s = 0.05;     ///< least time commanded open before closing [s], >= 0
  double open_time_s = 0.004;   ///< ramp 0 → 1 [s], >= period
  double close_time_s = 0.02;   ///< ramp 1 → 0 [s], >= period
  double horizon_s = 0.01;      ///< H: how far ahead the valve must keep up [s], in [period, 1]
  double force_tolerance_n = 300.0;  ///< F_tol: force error the deficit may cause within H [N], >= 0
  double relief_ratio = 0.75;   ///< |f_a| at this fraction of P_s A_p counts as saturated, (0, 1]
  double error_open_n = 800.0;  ///< |f_a − f_d| that counts as not following [N], > 0

  Problems validate(const std::string& prefix, double period_s) const;
};

/// What the blend reads each period (measured, and the force loop's demand).
struct BlendInput {
  double susp_vel_mps = 0.0;  ///< ż_s − ż_u
  double f_a_n = 0.0;         ///< measured actuator force
  double x_sp_m = 0.0;        ///< measured spool position
  double f_d_n = 0.0;
  double df_d_nps = 0.0;
  bool force_saturated = false;  ///< ForceDemand::saturated
};

/// u of the header (the flow part) for the controllers' valve model; +inf when
/// the valve has no pressure left to pass flow in the required direction.
double valve_utilisation(const model::ActuatorParams& a, double horizon_s, double force_tolerance_n,
                         const BlendInput& in);

class BypassBlend {
 public:
  enum class Phase : std::uint8_t { closed, opening, closing };

  /// `valve`: the controllers' actuator model.
  BypassBlend(const BypassBlendParams& params, const model::ActuatorParams& valve, double period_s);

  void reset() noexcept;
  /// One period: the bypass command o_cmd ∈ [0, 1].
  double update(const BlendInput& in) noexcept;

  double command() const noexcept { return command_; }
  double last_utilisation() const noexcept { return last_u_; }
  Phase phase() const noexcept { return phase_; }
  /// Times the blend started opening.
  std::uint64_t openings() const noexcept { return openings_; }

 private:
  BypassBlendParams params_;
  model::ActuatorParams valve_;
  double period_s_;
  Phase phase_ = Phase::closed;
  int above_ = 0;
  double open_for_s_ = 0.0;
  double command_ = 0.0;
  double last_u_ = 0.0;
  std::uint64_t openings_ = 0;
};

}  // namespace hil::control
