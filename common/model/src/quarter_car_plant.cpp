#include "hil/model/quarter_car_plant.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include "hil/model/play_operator.h"

namespace hil::model {

double valve_opening_m(const ActuatorParams& actuator, double x_v_anchor, double x_sp_m) {
  return play_output(x_v_anchor, x_sp_m, actuator.play_half_width_m());
}

EffectiveRoad effective_road(const PlantParams& params, const PlantVector& x, const road::RoadPoint& road_raw) {
  if (params.road_filter.enabled) return {x[kZrf], x[kDzrf]};
  return {road_raw.z_r_m, road_raw.dz_r_mps};
}

PlantCoefficients::PlantCoefficients(const PlantParams& p)
    : params(p),
      actuator_active(p.actuator_active),
      hold_mechanics(p.hold_mechanics),
      filter_enabled(p.road_filter.enabled),
      b_s(p.vehicle.b_s_nspm),
      k_s(p.vehicle.k_s_npm),
      b_t(p.vehicle.b_t_nspm),
      k_t(p.vehicle.k_t_npm),
      inv_m_s(1.0 / p.vehicle.m_s_kg),
      inv_m_u(1.0 / p.vehicle.m_u_kg),
      inv_tau(1.0 / p.actuator.tau_s),
      beta(p.actuator.beta_per_s),
      alpha_A_p2(p.actuator.alpha_npm5 * p.actuator.A_p_m2 * p.actuator.A_p_m2),
      gamma_sqrt_A_p(p.actuator.gamma * std::sqrt(p.actuator.A_p_m2)),
      force_limit(p.actuator.force_limit_n()),
      stroke(p.actuator.spool_stroke_m),
      play_half_width(p.actuator.play_half_width_m()),
      blow_off(p.bypass.enabled && p.bypass.blow_off),
      relief_gain(p.actuator.alpha_npm5 * p.actuator.full_stroke_flow_m3ps(p.actuator.P_s_pa) /
                  (p.actuator.P_s_pa * (1.0 - p.bypass.crack_ratio))),
      relief_crack_n(p.bypass.crack_ratio * p.actuator.force_limit_n()),
      bypass_gain(p.bypass.enabled ? p.actuator.alpha_npm5 * p.bypass.flow_coefficient() : 0.0),
      inv_A_p(1.0 / p.actuator.A_p_m2),
      bypass_transition_pa(p.bypass.transition_bar * 1e5),
      bypass_rate_max(bypass_gain / std::sqrt(bypass_transition_pa)),
      filter_w(2.0 * std::numbers::pi * p.road_filter.cutoff_hz),
      filter_w2(filter_w * filter_w),
      two_filter_w(2.0 * filter_w) {}

PlantVector plant_derivative(const PlantParams& params, const PlantVector& x, double i_sv_m,
                             const road::RoadPoint& road_raw, double x_v_anchor) {
  return plant_derivative(PlantCoefficients(params), x, i_sv_m, road_raw, x_v_anchor);
}

namespace {
/// RK4's stability bound on the negative real axis is |rate·h| <= 2.78; the
/// plant keeps 2 (the blow-off's and the bypass's modes are real and fast).
constexpr double kRk4StableRateStep = 2.0;
}  // namespace

QuarterCarPlant::QuarterCarPlant(const PlantParams& params, const road::Road& road)
    : params_(params),
      coeff_((throw_if_any(params.validate(), "plant parameters"), params)),
      road_(&road),
      condition_(ActuatorCondition::nominal(params.actuator)) {
  base_step_s_ = params_.integrator.max_step_s;
  if (coeff_.blow_off && params_.actuator_active) {
    base_step_s_ = std::min(base_step_s_, kRk4StableRateStep / coeff_.relief_gain);
  }
  reset();
}

void QuarterCarPlant::set_actuator_condition(const ActuatorCondition& c) noexcept {
  const ActuatorParams& a = params_.actuator;
  condition_ = c;
  // The same products as PlantCoefficients' (so the nominal condition is the
  // built plant bit for bit); the relief keeps its nominal crack force.
  coeff_.gamma_sqrt_A_p = c.flow_gain * (a.gamma * std::sqrt(a.A_p_m2));
  coeff_.force_limit = c.supply_pressure_pa * a.A_p_m2;
  coeff_.beta = c.beta_per_s;
  if (params_.actuator_active) x_[kFa] = std::clamp(x_[kFa], -coeff_.force_limit, coeff_.force_limit);
  set_bypass_command(bypass_request_);
}

void QuarterCarPlant::set_bypass_command(double opening) noexcept {
  bypass_request_ = opening;
  if (condition_.bypass_command) opening = *condition_.bypass_command;
  bypass_cmd_ = std::isnan(opening) ? 1.0 : std::clamp(opening, 0.0, 1.0);
  // A command below the seat opening cannot lift the poppet: closed.
  if (bypass_cmd_ < params_.bypass.seat_opening) bypass_cmd_ = 0.0;
}

int QuarterCarPlant::substeps_with_bypass(double dt_s, double opening) const {
  const double rate = coeff_.bypass_rate_max * std::clamp(opening, 0.0, 1.0);
  const int n_bypass = static_cast<int>(std::ceil(dt_s * rate / kRk4StableRateStep - 1e-9));
  return std::max(substeps_for(dt_s), n_bypass);
}

void QuarterCarPlant::reset(double t0_s) {
  x_.setZero();
  x_v_ = 0.0;
  t_s_ = t0_s;
  i_sv_applied_m_ = 0.0;
  set_bypass_command(0.0);
  bypass_opening_ = 0.0;
  road_now_ = road_->sample(t0_s);
  if (params_.road_filter.enabled) {
    // Start the filter on the road, at rest, so a road that starts away from 0 has no transient.
    x_[kZrf] = road_now_.z_r_m;
  }
}

void QuarterCarPlant::set_state(const PlantVector& x, double t_s) { set_state(x, t_s, x[kXsp]); }

void QuarterCarPlant::set_state(const PlantVector& x, double t_s, double x_v_m) {
  x_ = x;
  t_s_ = t_s;
  road_now_ = road_->sample(t_s);
  x_v_ = x_v_m;
  project_onto_limits();  // also x_v onto the play band of the (clamped) x_sp
}

int QuarterCarPlant::substeps_for(double dt_s) const {
  // A fixed-rate caller's interval (k+1)·dt − k·dt moves only at rounding level
  // from one advance to the next: the last count is returned while dt_s stays
  // inside the band that gives it, sparing a division and a ceil on the
  // advance's critical path (≈ 2 % of an open-loop `hil sim` run).
  if (dt_s > substeps_band_.lo_s && dt_s < substeps_band_.hi_s) return substeps_band_.n;
  const double h = base_step_s_;
  const int n = std::max(1, static_cast<int>(std::ceil(dt_s / h - 1e-9)));
  // ceil(q − 1e-9) = n for q = dt/h in (n − 1 + 1e-9, n + 1e-9]; the band keeps
  // 1e-12 relative inside that, far above the rounding of the division, the
  // subtraction and the band's own products (1e-16), so inside it the formula
  // above gives n again (tested against it). Any dt below the band gives 1.
  substeps_band_.lo_s = n == 1 ? -std::numeric_limits<double>::infinity() : (n - 1 + 1e-9) * h * (1.0 + 1e-12);
  substeps_band_.hi_s = (n + 1e-9) * h * (1.0 - 1e-12);
  substeps_band_.n = n;
  return n;
}

void QuarterCarPlant::project_onto_limits() {
  detail::PlantScalars x = detail::PlantScalars::from(x_);
  detail::with_layout(coeff_, [&](auto layout) { detail::project_onto_limits<decltype(layout)>(coeff_, x, x_v_); });
  x_ = x.to_vector();
}

void QuarterCarPlant::advance(double i_sv_m, double dt_s) { advance_to(i_sv_m, t_s_ + dt_s); }

void QuarterCarPlant::advance_to(double i_sv_m, double t_end_s) {
  i_sv_applied_m_ = i_sv_m;
  // Eq. (3)'s command clipped to the stroke once: it is held over the whole
  // advance. A stuck spool is "commanded" where it is: ẋ_sp = 0 exactly.
  const double i_sv = condition_.spool_stuck ? x_[kXsp] : std::clamp(i_sv_m, -coeff_.stroke, coeff_.stroke);
  const bool bypass_in_play = coeff_.bypass_gain > 0.0 && params_.actuator_active &&
                              (bypass_opening_ > 0.0 || bypass_cmd_ > 0.0);
  if (bypass_in_play) {
    const int n = substeps_with_bypass(t_end_s - t_s_, std::max(bypass_opening_, bypass_cmd_));
    detail::with_layout(coeff_, [&](auto layout) { integrate_with_bypass<decltype(layout)>(i_sv, t_end_s, n); });
    return;
  }
  const int n = substeps_for(t_end_s - t_s_);
  detail::with_layout(coeff_, [&](auto layout) { integrate<decltype(layout)>(i_sv, t_end_s, n); });
}

namespace {

/// One advance's sub-steps on locals, so the compiler need not assume the
/// state's stores alias the coefficients. Inlined into each instruction-set
/// variant below. kChunk (the road buffers' length) is a template argument so
/// k % kChunk stays a mask, not a division per sub-step.
template <class Layout, int kChunk>
[[gnu::always_inline]] inline void run_substeps(const PlantCoefficients& c, const road::Road& road,
                                                const road::SubstepGrid& grid, double i_sv, detail::PlantScalars& x_io,
                                                double& x_v_io, road::RoadPoint& r0_io, road::RoadPoint* mid,
                                                road::RoadPoint* end) {
  const detail::SubstepLength len(grid.h_s);
  detail::PlantScalars x = x_io;
  double x_v = x_v_io;
  road::RoadPoint r0 = r0_io;
  // The road for a chunk of sub-steps in one call (times from the grid, never
  // accumulated, so lockstep and sim agree bit for bit).
  for (int k = 0; k < grid.n; ++k) {
    const int j = k % kChunk;
    if (j == 0) road.sample_substeps(grid, k, std::min(kChunk, grid.n - k), mid, end);
    detail::rk4_substep<Layout>(c, x, x_v, i_sv, r0, mid[j], end[j], len);
    detail::project_onto_limits<Layout>(c, x, x_v);
    r0 = end[j];
  }
  x_io = x;
  x_v_io = x_v;
  r0_io = r0;
}

/// The loop as compiled for the baseline x86-64 (SSE2)...
template <class Layout, int kChunk>
[[gnu::noinline]] void run_substeps_baseline(const PlantCoefficients& c, const road::Road& road,
                                             const road::SubstepGrid& grid, double i_sv, detail::PlantScalars& x,
                                             double& x_v, road::RoadPoint& r0, road::RoadPoint* mid,
                                             road::RoadPoint* end) {
  run_substeps<Layout, kChunk>(c, road, grid, i_sv, x, x_v, r0, mid, end);
}

#if defined(__x86_64__) && defined(__GNUC__)
/// ...and with AVX's three-operand (VEX) encoding of the same scalar
/// operations, which needs no register copy before an operation that
/// overwrites its input (SSE2's two-operand form does; the stages read every
/// state and rate several times): 12 % fewer instructions in the loop. AVX
/// without FMA (nothing is contracted) and without vectorising
/// (-fno-tree-vectorize on this file): the same IEEE operations in the same
/// order, so the same bits (tested).
template <class Layout, int kChunk>
[[gnu::target("avx"), gnu::noinline]] void run_substeps_avx(const PlantCoefficients& c, const road::Road& road,
                                                            const road::SubstepGrid& grid, double i_sv,
                                                            detail::PlantScalars& x, double& x_v, road::RoadPoint& r0,
                                                            road::RoadPoint* mid, road::RoadPoint* end) {
  run_substeps<Layout, kChunk>(c, road, grid, i_sv, x, x_v, r0, mid, end);
}

/// ...and with AVX-512's EVEX encoding, whose 32 vector registers hold the
/// stages' states, rates and sums that spill to the stack with 16 (AVX):
/// open-loop ×1.05, plant alone ×1.08 (paired). Still scalar, the same operations: AVX-512F
/// brings FMA with it, so this file is compiled with -ffp-contract=off
/// (common/model/CMakeLists.txt), or mul+add pairs would be fused.
template <class Layout, int kChunk>
[[gnu::target("avx512f"), gnu::noinline]] void run_substeps_avx512(const PlantCoefficients& c, const road::Road& road,
                                                                   const road::SubstepGrid& grid, double i_sv,
                                                                   detail::PlantScalars& x, double& x_v,
                                                                   road::RoadPoint& r0, road::RoadPoint* mid,
                                                                   road::RoadPoint* end) {
  run_substeps<Layout, kChunk>(c, road, grid, i_sv, x, x_v, r0, mid, end);
}
#endif

}  // namespace

bool integrator_isa_supported(IntegratorIsa isa) {
  switch (isa) {
    case IntegratorIsa::baseline:
      return true;
    case IntegratorIsa::avx:
    case IntegratorIsa::avx512:
#if defined(__x86_64__) && defined(__GNUC__)
      // __builtin_cpu_init is idempotent; needed if a plant is built during
      // static initialisation. libgcc also checks that the OS saves the
      // registers (XCR0), so "supported" means usable here.
      __builtin_cpu_init();
      return isa == IntegratorIsa::avx ? __builtin_cpu_supports("avx") : __builtin_cpu_supports("avx512f");
#else
      return false;
#endif
  }
  return false;
}

IntegratorIsa best_integrator_isa() {
  for (const IntegratorIsa isa : {IntegratorIsa::avx512, IntegratorIsa::avx}) {
    if (integrator_isa_supported(isa)) return isa;
  }
  return IntegratorIsa::baseline;
}

std::string_view to_string(IntegratorIsa isa) {
  switch (isa) {
    case IntegratorIsa::baseline:
      return "baseline";
    case IntegratorIsa::avx:
      return "avx";
    case IntegratorIsa::avx512:
      return "avx512";
  }
  return "unknown";
}

void QuarterCarPlant::set_integrator_isa(IntegratorIsa isa) {
  if (!integrator_isa_supported(isa)) {
    throw std::invalid_argument("integrator instruction set '" + std::string(to_string(isa)) +
                                "' is not supported by this CPU");
  }
  isa_ = isa;
}

template <class Layout>
void QuarterCarPlant::integrate(double i_sv, double t_end_s, int n) {
  const road::SubstepGrid grid{t_s_, t_end_s, n};
  detail::PlantScalars x = detail::PlantScalars::from(x_);
#if defined(__x86_64__) && defined(__GNUC__)
  if (isa_ == IntegratorIsa::avx512) {
    run_substeps_avx512<Layout, kRoadChunk>(coeff_, *road_, grid, i_sv, x, x_v_, road_now_, road_mid_.data(),
                                            road_end_.data());
  } else if (isa_ == IntegratorIsa::avx) {
    run_substeps_avx<Layout, kRoadChunk>(coeff_, *road_, grid, i_sv, x, x_v_, road_now_, road_mid_.data(),
                                         road_end_.data());
  } else
#endif
  {
    run_substeps_baseline<Layout, kRoadChunk>(coeff_, *road_, grid, i_sv, x, x_v_, road_now_, road_mid_.data(),
                                              road_end_.data());
  }
  x_ = x.to_vector();
  t_s_ = t_end_s;
}

template <class Layout>
void QuarterCarPlant::integrate_with_bypass(double i_sv, double t_end_s, int n) {
  const road::SubstepGrid grid{t_s_, t_end_s, n};
  const detail::SubstepLength len(grid.h_s);
  const BypassParams& b = params_.bypass;
  // The lag's exact solution over one sub-step, o → o_cmd + (o − o_cmd) e^{−h/τ_b}.
  const double decay = std::exp(-grid.h_s / b.time_constant_s);
  detail::PlantScalars x = detail::PlantScalars::from(x_);
  for (int k = 0; k < grid.n; ++k) {
    const int j = k % kRoadChunk;
    if (j == 0) road_->sample_substeps(grid, k, std::min(kRoadChunk, grid.n - k), road_mid_.data(), road_end_.data());
    detail::rk4_substep_textbook<Layout>(coeff_, x, x_v_, i_sv, road_now_, road_mid_[j], road_end_[j], len,
                                         bypass_opening_);
    detail::project_onto_limits<Layout>(coeff_, x, x_v_);
    road_now_ = road_end_[j];
    bypass_opening_ = bypass_cmd_ + (bypass_opening_ - bypass_cmd_) * decay;
    if (bypass_cmd_ == 0.0 && bypass_opening_ < b.seat_opening) bypass_opening_ = 0.0;  // seated
  }
  x_ = x.to_vector();
  t_s_ = t_end_s;
}

PlantTruth QuarterCarPlant::truth() const {
  const road::RoadPoint& raw = road_now_;
  // The accelerations: eq. (1)-(2)'s rates, without eq. (4)'s root (ḟ_a is not reported).
  const double i_sv_clipped_m = std::clamp(i_sv_applied_m_, -coeff_.stroke, coeff_.stroke);
  const detail::PlantScalars dx = detail::with_layout(coeff_, [&](auto layout) {
    return detail::rates_but_actuator<decltype(layout)>(coeff_, detail::PlantScalars::from(x_), i_sv_clipped_m, raw);
  });
  const EffectiveRoad road = effective_road(params_, x_, raw);
  const VehicleParams& v = params_.vehicle;
  PlantTruth out;
  out.t_s = t_s_;
  out.z_r_m = road.z_r_m;
  out.dz_r_mps = road.dz_r_mps;
  out.z_s_m = x_[kZs];
  out.dz_s_mps = x_[kDzs];
  out.ddz_s_mps2 = dx.dz_s;
  out.z_u_m = x_[kZu];
  out.dz_u_mps = x_[kDzu];
  out.ddz_u_mps2 = dx.dz_u;
  out.f_a_n = params_.actuator_active ? x_[kFa] : 0.0;
  out.x_sp_m = x_[kXsp];
  out.x_v_m = x_v_;
  out.i_sv_applied_m = i_sv_applied_m_;
  out.bypass_opening = bypass_opening_;
  out.tyre_load_n = v.b_t_nspm * (road.dz_r_mps - x_[kDzu]) + v.k_t_npm * (road.z_r_m - x_[kZu]);
  return out;
}

}  // namespace hil::model
