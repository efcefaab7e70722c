#pragma once
/// @file quarter_car_plant.h
/// The simulated plant: quarter car (eq. 1-2), servo valve (eq. 3), play
/// element and hydraulic actuator (eq. 4), optional road filter.
///
/// State x (metres, m/s, newtons from static equilibrium):
///   [z_s, ż_s, z_u, ż_u, f_a, x_sp, z_rf, ż_rf]
///
///   m_s z̈_s = −b_s(ż_s − ż_u) − k_s(z_s − z_u) + f_a                        (1)
///   m_u z̈_u =  b_s(ż_s − ż_u) + k_s(z_s − z_u) − f_a
///              + b_t(ż_r − ż_u) + k_t(z_r − z_u)                              (2)
///   ẋ_sp    = (i_sv − x_sp)/τ                                                 (3)
///   ḟ_a     = −α A_p²(ż_s − ż_u) − β f_a + γ A_p x_v sqrt(P_s − sgn(x_v) f_a/A_p)   (4)
///   x_v     = B(x_sp), the play operator (Fig. 3)
///   ḟ_a    −= α A_p (Q_b(o, f_a) + Q_r(f_a))   bypass and blow-off (BypassParams)
///   ȯ       = (o_cmd − o)/τ_b                    the bypass opening, o ∈ [0, 1]
///
/// Limits handled explicitly so no NaN can come out:
///  - the square-root argument is clamped at 0 (no flow against a pressure
///    the supply cannot overcome);
///  - |f_a| ≤ P_s A_p (pressure relief): at the limit ḟ_a may only point
///    inwards, and f_a is clamped after every sub-step;
///  - |x_sp| ≤ spool stroke (end stops), likewise; i_sv is clipped to the stroke.
///
/// Input: i_sv and the bypass command held constant (zero-order hold) over
/// advance(dt); dt is split into the fewest equal RK4 sub-steps no longer
/// than integrator.max_step_s (and, with the blow-off, than 2/(α K_r), and,
/// while the bypass is open, than 2/(α K_b o/sqrt(P_tr)): RK4's stability
/// bound on the real axis is 2.78/rate). The bypass opening follows its
/// command exactly (the lag's solution) from sub-step to sub-step and is
/// frozen within one.
/// The play operator's memory is updated after each sub-step; within a
/// sub-step it is frozen (x_v = clamp(anchor, x_sp ± h) stays continuous).

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <cmath>
#include <string_view>
#include <type_traits>

#include "hil/core/signals.h"
#include "hil/model/actuator_faults.h"
#include "hil/model/plant_params.h"
#include "hil/model/play_operator.h"
#include "hil/road/road.h"

namespace hil::model {

using PlantVector = Eigen::Matrix<double, 8, 1>;

/// Indices into PlantVector.
enum PlantIndex : Eigen::Index {
  kZs = 0, kDzs, kZu, kDzu, kFa, kXsp, kZrf, kDzrf,
};

/// The name of state component `i` with its unit ("z_s_m", ... "dz_rf_mps"), for messages.
inline const char* plant_state_name(Eigen::Index i) noexcept {
  static constexpr const char* kNames[] = {"z_s_m", "dz_s_mps", "z_u_m", "dz_u_mps",
                                           "f_a_n", "x_sp_m",   "z_rf_m", "dz_rf_mps"};
  return i >= 0 && i < 8 ? kNames[i] : "?";
}

/// The first state component that is NaN or infinite, or -1 if all are
/// finite (a diverged integration: the caller stops and says which one).
/// Real-time safe.
inline Eigen::Index first_non_finite(const PlantVector& x) noexcept {
  if (x.allFinite()) return -1;
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    if (!std::isfinite(x[i])) return i;
  }
  return -1;
}

/// Road input the mechanics see after the optional filter.
struct EffectiveRoad {
  double z_r_m;
  double dz_r_mps;
};

/// The plant's parameters folded into the products and inverses the ODE
/// uses, computed once (the right-hand side runs ~280 000 times per simulated
/// 7 s, and divisions dominate it otherwise). Plain copies of the parameters
/// the right-hand side reads, so its inner loop touches one flat struct.
struct PlantCoefficients {
  explicit PlantCoefficients(const PlantParams& params);
  PlantParams params;
  // Mode switches (PlantParams).
  bool actuator_active, hold_mechanics, filter_enabled;  // the play: play_half_width 0 when off
  // Vehicle (1)-(2).
  double b_s, k_s, b_t, k_t;
  double inv_m_s, inv_m_u;
  // Valve (3) and actuator (4).
  double inv_tau;
  double beta;            ///< β [1/s]
  double alpha_A_p2;      ///< α A_p², the oil column's stiffness [N/m]
  double gamma_sqrt_A_p;  ///< γ √A_p: eq. (4)'s flow gain with 1/√A_p taken out of the root
  double force_limit;     ///< P_s A_p [N]
  double stroke;       ///< spool stroke [m]
  double play_half_width;  ///< backlash half-width h [m]; 0 with the play switched off (B = identity)
  // Bypass and blow-off (BypassParams; the bypass only while open).
  bool blow_off;
  double relief_gain;       ///< α K_r [1/s]
  double relief_crack_n;    ///< P_c A_p [N]
  double bypass_gain;       ///< α K_b: ḟ_a −= bypass_gain · o · f_a / sqrt(max(|f_a|/A_p, P_tr)) [√Pa/s]
  double inv_A_p;           ///< 1/A_p [1/m²]
  double bypass_transition_pa;  ///< P_tr [Pa]
  double bypass_rate_max;   ///< the fully open bypass's fastest rate α K_b/sqrt(P_tr) [1/s]
  // Road filter.
  double filter_w, filter_w2;
  double two_filter_w;  ///< 2ω (the critically damped filter's damping term)
};

namespace detail {

/// The state, or its rate, as named scalars in PlantVector order. The
/// integrator works on these: eight plain doubles stay in registers through
/// the four RK4 stages instead of round-tripping through memory, which is
/// most of the sub-step's latency (the f_a → sqrt → ḟ_a chain of eq. 4 is
/// serial through the stages).
struct PlantScalars {
  double z_s, dz_s, z_u, dz_u, f_a, x_sp, z_rf, dz_rf;

  static PlantScalars from(const PlantVector& v) {
    return {v[kZs], v[kDzs], v[kZu], v[kDzu], v[kFa], v[kXsp], v[kZrf], v[kDzrf]};
  }
  PlantVector to_vector() const {
    PlantVector v;
    v << z_s, dz_s, z_u, dz_u, f_a, x_sp, z_rf, dz_rf;
    return v;
  }
};

/// Which parts of the model a run integrates (PlantParams::actuator_active,
/// road_filter.enabled, !hold_mechanics), as template arguments of the
/// integrator: the states a switched-off part leaves constant (f_a ≡ 0;
/// z_rf, ż_rf unused; body and wheel held) then cost nothing in the stages,
/// and the switches no branch per stage.
template <bool kActuator, bool kFilter, bool kMechanics = true>
struct PlantLayout {
  static constexpr bool actuator = kActuator;
  static constexpr bool filter = kFilter;
  static constexpr bool mechanics = kMechanics;
};

/// Calls f(PlantLayout<...>{}) for the switches of `c`.
template <class F>
[[gnu::always_inline]] inline decltype(auto) with_layout(const PlantCoefficients& c, F&& f) {
  const auto with_filter = [&](auto actuator, auto mechanics) -> decltype(auto) {
    return c.filter_enabled ? f(PlantLayout<actuator(), true, mechanics()>{})
                            : f(PlantLayout<actuator(), false, mechanics()>{});
  };
  const auto with_actuator = [&](auto mechanics) -> decltype(auto) {
    return c.actuator_active ? with_filter(std::true_type{}, mechanics) : with_filter(std::false_type{}, mechanics);
  };
  return c.hold_mechanics ? with_actuator(std::false_type{}) : with_actuator(std::true_type{});
}

/// x + a·k component-wise: an RK4 stage point. States the layout leaves
/// constant (rate 0) are copied: x + a·0 = x.
template <class Layout>
[[gnu::always_inline]] inline PlantScalars stage_point(const PlantScalars& x, double a, const PlantScalars& k) {
  PlantScalars s = x;
  if constexpr (Layout::mechanics) {
    s.z_s += a * k.z_s;
    s.dz_s += a * k.dz_s;
    s.z_u += a * k.z_u;
    s.dz_u += a * k.dz_u;
  }
  if constexpr (Layout::actuator) s.f_a += a * k.f_a;
  s.x_sp += a * k.x_sp;
  if constexpr (Layout::filter) {
    s.z_rf += a * k.z_rf;
    s.dz_rf += a * k.dz_rf;
  }
  return s;
}

/// RK4's weighted sum k1 + 2 k2 + 2 k3 + k4, built up as the stages come:
/// the same additions in the same order as the textbook formula
/// ((k1 + 2 k2) + 2 k3) + k4, so results are bit for bit those of keeping all
/// four k. Keeping them had the 16 XMM registers spill on every stage
/// (the open-loop sub-step 14 % slower); this way one stage's rates are live.
template <class Layout>
struct Rk4Sum {
  explicit Rk4Sum(const PlantScalars& k1) : sum(k1) {}
  void add_middle(const PlantScalars& k) { sum = stage_point<Layout>(sum, 2.0, k); }  ///< k2, k3
  void add_last(const PlantScalars& k4) { sum = stage_point<Layout>(sum, 1.0, k4); }
  /// x + (h/6)·sum: the sub-step's end.
  PlantScalars step_from(const PlantScalars& x, double sixth_h) const { return stage_point<Layout>(x, sixth_h, sum); }
  PlantScalars sum;
};

/// A rate that would push a state beyond a one-sided limit is cut to zero.
constexpr double stop_at_limits(double value, double rate, double limit) {
  if (value < limit && value > -limit) [[likely]] return rate;  // inside: one test for the common case
  if (value >= limit && rate > 0.0) return 0.0;
  if (value <= -limit && rate < 0.0) return 0.0;
  return rate;
}

/// sgn(x_v)·v, exact (a sign change), without a branch. At x_v = 0 it is ±v
/// where sgn would give 0: it only ever multiplies f_a inside the margin, whose
/// root is then multiplied by the flow gain γ √A_p x_v = 0, so ḟ_a is the same.
[[gnu::always_inline]] inline double signed_by(double x_v, double v) { return std::copysign(1.0, x_v) * v; }

/// Spool position at the orifice (Fig. 3) for the sub-step's play memory
/// (play_half_width 0 without the play: the clamp returns x_sp itself).
[[gnu::always_inline]] inline double valve_opening(const PlantCoefficients& c, double x_v_anchor, double x_sp_m) {
  return play_output(x_v_anchor, x_sp_m, c.play_half_width);
}

/// Eq. (4)'s rate at one point, kept as its parts:
///   ḟ_a = other + gain·root,  other = −α A_p² (ż_s − ż_u) − β f_a,  gain = γ √A_p x_v,
///   root = sqrt(max(0, margin)),  margin = A_p P_s − sgn(x_v) f_a   [N],
/// which is γ A_p x_v sqrt(P_s − sgn(x_v) f_a / A_p) with 1/√A_p moved out of
/// the root (one multiply less on the serial chain). The integrator carries
/// the parts from stage to stage (margin_at_stage, f_a_after_substep).
struct ActuatorRate {
  double other;  ///< −α A_p² (ż_s − ż_u) − β f_a [N/s], and the blow-off's and bypass's flow when they pass any
  double gain;   ///< γ √A_p x_v
  double root;   ///< sqrt(max(0, margin)) [√N]
  double rate;   ///< ḟ_a [N/s], after stop_at_limits
};

/// Adds the blow-off's share of ḟ_a, −α A_p Q_r, to `other` once it has
/// cracked. A branch, not an added 0: below the crack pressure (nearly always)
/// nothing joins the stage-to-stage chain of eq. (4).
[[gnu::always_inline]] inline void add_blow_off(const PlantCoefficients& c, double f_a, double& other) {
  const double over = std::abs(f_a) - c.relief_crack_n;
  if (over > 0.0 && c.blow_off) [[unlikely]] other -= c.relief_gain * std::copysign(over, f_a);
}

/// The bypass's share of ḟ_a at opening o, −α A_p Q_b.
[[gnu::always_inline]] inline double bypass_rate(const PlantCoefficients& c, double f_a, double opening) {
  return -c.bypass_gain * opening * f_a / std::sqrt(std::max(std::abs(f_a) * c.inv_A_p, c.bypass_transition_pa));
}

[[gnu::always_inline]] inline ActuatorRate actuator_rate(const PlantCoefficients& c, const PlantScalars& x, double x_v,
                                                         double margin_n, double bypass_opening = 0.0) {
  ActuatorRate a;
  a.other = -c.alpha_A_p2 * (x.dz_s - x.dz_u) - c.beta * x.f_a;
  add_blow_off(c, x.f_a, a.other);
  if (bypass_opening > 0.0) a.other += bypass_rate(c, x.f_a, bypass_opening);
  a.gain = c.gamma_sqrt_A_p * x_v;
  a.root = std::sqrt(std::max(0.0, margin_n));
  a.rate = stop_at_limits(x.f_a, a.other + a.gain * a.root, c.force_limit);
  return a;
}

/// The margin A_p P_s − sgn(x_v) f at the next RK4 stage point f = f_a0 + a·ḟ_a,
/// where ḟ_a = r was evaluated at force f_a_at, for that stage's opening x_v.
/// Equal to c.force_limit − signed_by(x_v, f_a0 + a·r.rate) up to rounding,
/// but expanded so the stage-to-stage chain is root → × → − → max → sqrt:
/// the sum other + gain·root and the stage point's f_a are off it. Where
/// stop_at_limits may have cut the rate (f_a_at at a limit) the rate is used as it is.
[[gnu::always_inline]] inline double margin_at_stage(const PlantCoefficients& c, double f_a0, double x_v, double a,
                                                     double f_a_at, const ActuatorRate& r) {
  const double base = c.force_limit - signed_by(x_v, f_a0);
  if (std::abs(f_a_at) >= c.force_limit) [[unlikely]] return base - signed_by(x_v, a * r.rate);
  return (base - signed_by(x_v, a * r.other)) - signed_by(x_v, a * r.gain) * r.root;
}

/// f_a after an RK4 sub-step, f_a0 + (h/6)(k1 + 2 k2 + 2 k3 + k4), from
/// k123 = k1 + 2 k2 + 2 k3 and k4's parts expanded as in margin_at_stage (k4
/// evaluated at force f_a_at4).
[[gnu::always_inline]] inline double f_a_after_substep(const PlantCoefficients& c, double f_a0, double sixth_h,
                                                       double k123, double f_a_at4, const ActuatorRate& r4) {
  if (std::abs(f_a_at4) >= c.force_limit) [[unlikely]] return f_a0 + sixth_h * (k123 + r4.rate);
  return (f_a0 + sixth_h * (k123 + r4.other)) + (sixth_h * r4.gain) * r4.root;
}

/// Every rate but ḟ_a (left 0): road filter, eq. (1)-(2) with the force x.f_a,
/// and the valve (3), with the valve command already clipped to the stroke
/// (i_sv_clipped_m = clamp(i_sv, ±stroke), constant over a sub-step, so the
/// integrator clips once per advance).
template <class Layout>
[[gnu::always_inline]] inline PlantScalars rates_but_actuator(const PlantCoefficients& c, const PlantScalars& x,
                                                              double i_sv_clipped_m, const road::RoadPoint& road_raw) {
  PlantScalars dx{};

  // Road filter (critically damped second order), driven by the raw road.
  double z_r_m = road_raw.z_r_m;
  double dz_r_mps = road_raw.dz_r_mps;
  if constexpr (Layout::filter) {
    dx.z_rf = x.dz_rf;
    dx.dz_rf = c.filter_w2 * (road_raw.z_r_m - x.z_rf) - c.two_filter_w * x.dz_rf;
    z_r_m = x.z_rf;
    dz_r_mps = x.dz_rf;
  }

  const double f_a = Layout::actuator ? x.f_a : 0.0;
  const double susp_vel = x.dz_s - x.dz_u;

  if constexpr (Layout::mechanics) {
    const double f_susp = c.b_s * susp_vel + c.k_s * (x.z_s - x.z_u);
    const double f_tyre = c.b_t * (dz_r_mps - x.dz_u) + c.k_t * (z_r_m - x.z_u);
    dx.z_s = x.dz_s;
    dx.dz_s = (-f_susp + f_a) * c.inv_m_s;                 // (1)
    dx.z_u = x.dz_u;
    dx.dz_u = (f_susp - f_a + f_tyre) * c.inv_m_u;         // (2)
  }

  // Servo valve (3). No end-stop test on the rate: it points towards the
  // clipped command, inside the stroke, so at an end stop it is 0 or points
  // inwards (stop_at_limits would never cut it). An RK4 overshoot past a stop
  // is clamped after the sub-step (project_onto_limits).
  dx.x_sp = (i_sv_clipped_m - x.x_sp) * c.inv_tau;
  return dx;
}

/// The right-hand side (1)-(4) at one point, with the bypass at `bypass_opening`.
/// The fast integrator does not call it for the actuator (rk4_substep carries
/// eq. 4's parts across the stages); the textbook one, truth() and
/// plant_derivative() do.
template <class Layout>
[[gnu::always_inline]] inline PlantScalars plant_rates(const PlantCoefficients& c, const PlantScalars& x,
                                                       double i_sv_clipped_m, const road::RoadPoint& road_raw,
                                                       double x_v_anchor, double bypass_opening = 0.0) {
  PlantScalars dx = rates_but_actuator<Layout>(c, x, i_sv_clipped_m, road_raw);
  // Actuator (4): the opening past the play (Fig. 3) sets flow and its direction.
  if constexpr (Layout::actuator) {
    const double x_v = valve_opening(c, x_v_anchor, x.x_sp);
    dx.f_a = actuator_rate(c, x, x_v, c.force_limit - signed_by(x_v, x.f_a), bypass_opening).rate;
  }
  return dx;
}

/// A sub-step's length and the fractions RK4 uses, computed once per advance.
struct SubstepLength {
  explicit SubstepLength(double h_s) : h(h_s), half_h(0.5 * h_s), sixth_h(h_s / 6.0) {}
  double h, half_h, sixth_h;
};

/// One classic RK4 sub-step of length h from x, the textbook formula on
/// plant_rates: the play memory and the bypass opening frozen within it; road
/// at the start, middle and end. What the plant integrates while the bypass
/// is open, and without the actuator.
template <class Layout>
[[gnu::always_inline]] inline void rk4_substep_textbook(const PlantCoefficients& c, PlantScalars& x, double x_v_anchor,
                                                        double i_sv_clipped_m, const road::RoadPoint& r0,
                                                        const road::RoadPoint& rm, const road::RoadPoint& r1,
                                                        const SubstepLength& len, double bypass_opening = 0.0) {
  const PlantScalars k1 = plant_rates<Layout>(c, x, i_sv_clipped_m, r0, x_v_anchor, bypass_opening);
  Rk4Sum<Layout> sum(k1);
  const PlantScalars k2 = plant_rates<Layout>(c, stage_point<Layout>(x, len.half_h, k1), i_sv_clipped_m, rm,
                                              x_v_anchor, bypass_opening);
  sum.add_middle(k2);
  const PlantScalars k3 = plant_rates<Layout>(c, stage_point<Layout>(x, len.half_h, k2), i_sv_clipped_m, rm,
                                              x_v_anchor, bypass_opening);
  sum.add_middle(k3);
  sum.add_last(plant_rates<Layout>(c, stage_point<Layout>(x, len.h, k3), i_sv_clipped_m, r1, x_v_anchor,
                                   bypass_opening));
  x = sum.step_from(x, len.sixth_h);
}

/// The same sub-step with the bypass closed, fast: with the actuator,
/// eq. (4) is evaluated from the previous stage's parts (margin_at_stage,
/// f_a_after_substep): the same stages up to rounding, with the serial
/// f_a → sqrt → ḟ_a chain that bounds the simulator's speed shortened from
/// (×, +, select, ×, −, max, sqrt, ×, +) to (×, −, max, sqrt) per stage.
template <class Layout>
[[gnu::always_inline]] inline void rk4_substep(const PlantCoefficients& c, PlantScalars& x, double x_v_anchor,
                                               double i_sv_clipped_m, const road::RoadPoint& r0,
                                               const road::RoadPoint& rm, const road::RoadPoint& r1,
                                               const SubstepLength& len) {
  const double h = len.h;
  const double half_h = len.half_h;
  const double sixth_h = len.sixth_h;
  if constexpr (!Layout::actuator) {
    rk4_substep_textbook<Layout>(c, x, x_v_anchor, i_sv_clipped_m, r0, rm, r1, len);
  } else {
    const auto stage = [&](const PlantScalars& p, const road::RoadPoint& r, double x_v, double margin_n,
                           ActuatorRate& a) __attribute__((always_inline)) {
      // Inlined by force: as a call, every state would go through memory four times a sub-step.
      PlantScalars k = rates_but_actuator<Layout>(c, p, i_sv_clipped_m, r);
      a = actuator_rate(c, p, x_v, margin_n);
      k.f_a = a.rate;
      return k;
    };
    ActuatorRate a1, a2, a3, a4;
    const double v1 = valve_opening(c, x_v_anchor, x.x_sp);
    const PlantScalars k1 = stage(x, r0, v1, c.force_limit - signed_by(v1, x.f_a), a1);
    Rk4Sum<Layout> sum(k1);
    const PlantScalars p2 = stage_point<Layout>(x, half_h, k1);
    const double v2 = valve_opening(c, x_v_anchor, p2.x_sp);
    const PlantScalars k2 = stage(p2, rm, v2, margin_at_stage(c, x.f_a, v2, half_h, x.f_a, a1), a2);
    sum.add_middle(k2);
    const PlantScalars p3 = stage_point<Layout>(x, half_h, k2);
    const double v3 = valve_opening(c, x_v_anchor, p3.x_sp);
    const PlantScalars k3 = stage(p3, rm, v3, margin_at_stage(c, x.f_a, v3, half_h, p2.f_a, a2), a3);
    sum.add_middle(k3);
    const PlantScalars p4 = stage_point<Layout>(x, h, k3);
    const double v4 = valve_opening(c, x_v_anchor, p4.x_sp);
    const PlantScalars k4 = stage(p4, r1, v4, margin_at_stage(c, x.f_a, v4, h, p3.f_a, a3), a4);
    // f_a from k4's parts (f_a_after_substep); sum.sum.f_a is k1 + 2 k2 + 2 k3 until add_last.
    const double f_a = f_a_after_substep(c, x.f_a, sixth_h, sum.sum.f_a, p4.f_a, a4);
    sum.add_last(k4);
    x = sum.step_from(x, sixth_h);
    x.f_a = f_a;
  }
}

/// After each sub-step: x_sp onto the end stops, f_a onto ±P_s A_p (or 0 when
/// passive), and the play memory x_v moved with the new x_sp.
template <class Layout>
[[gnu::always_inline]] inline void project_onto_limits(const PlantCoefficients& c, PlantScalars& x, double& x_v) {
  x.x_sp = std::clamp(x.x_sp, -c.stroke, c.stroke);
  x.f_a = Layout::actuator ? std::clamp(x.f_a, -c.force_limit, c.force_limit) : 0.0;
  x_v = valve_opening(c, x_v, x.x_sp);
}

}  // namespace detail

/// Right-hand side of the plant ODE. Pure: no state besides its arguments.
inline PlantVector plant_derivative(const PlantCoefficients& c, const PlantVector& x, double i_sv_m,
                                    const road::RoadPoint& road_raw, double x_v_anchor) {
  const double i_sv_clipped_m = std::clamp(i_sv_m, -c.stroke, c.stroke);
  return detail::with_layout(c, [&](auto layout) {
    return detail::plant_rates<decltype(layout)>(c, detail::PlantScalars::from(x), i_sv_clipped_m, road_raw,
                                                 x_v_anchor).to_vector();
  });
}

/// Same, from the parameters (builds the coefficients: for tests and tools).
/// @param x_v_anchor  play operator output at the start of the sub-step
PlantVector plant_derivative(const PlantParams& params, const PlantVector& x, double i_sv_m,
                             const road::RoadPoint& road_raw, double x_v_anchor);

/// Road under the tyre as the mechanics see it (filtered state or raw road).
EffectiveRoad effective_road(const PlantParams& params, const PlantVector& x,
                             const road::RoadPoint& road_raw);

/// Spool position at the orifice for spool position x_sp.
double valve_opening_m(const ActuatorParams& actuator, double x_v_anchor, double x_sp_m);

/// Which instruction set the integrator's inner loop is compiled for. All
/// give the same results bit for bit (the same scalar IEEE operations in the
/// same order, no fused multiply-add; tested): avx encodes them with three
/// operands (no register copies), avx512 also has 32 registers instead of 16
/// (no spills of the stages' states and sums; docs/performance.md).
enum class IntegratorIsa { baseline, avx, avx512 };

/// Whether this CPU runs `isa` (baseline: always).
bool integrator_isa_supported(IntegratorIsa isa);
/// The fastest supported: what a plant uses unless told otherwise.
IntegratorIsa best_integrator_isa();
std::string_view to_string(IntegratorIsa isa);

class QuarterCarPlant {
 public:
  /// @throws ConfigError listing every invalid parameter.
  QuarterCarPlant(const PlantParams& params, const road::Road& road);

  /// At rest at static equilibrium (all states 0) at time t0_s.
  void reset(double t0_s = 0.0);

  /// Sets the state directly (tests, restarts from a recorded state).
  /// The play memory is set to the opening consistent with x_sp.
  void set_state(const PlantVector& x, double t_s);
  /// The same with the play's memory given (x_v: its output, within x_sp ± h),
  /// as another plant had it: a hand-over that keeps the valve's opening.
  void set_state(const PlantVector& x, double t_s, double x_v_m);

  /// Integrates over dt_s with i_sv held. Real-time safe: no allocation.
  void advance(double i_sv_m, double dt_s);

  /// The bypass opening the next advances command, o_cmd ∈ [0, 1] (held, like
  /// i_sv; a stuck bypass keeps its own: set_actuator_condition). Out-of-range values are clipped, values below bypass.seat_opening
  /// close it; NaN opens it (the safe side: an open bypass is the passive
  /// suspension). No effect with bypass.enabled false or the actuator off.
  void set_bypass_command(double opening) noexcept;
  double bypass_command() const noexcept { return bypass_cmd_; }
  /// The bypass's opening now, o ∈ [0, 1].
  double bypass_opening() const noexcept { return bypass_opening_; }

  /// The actuator as its faults leave it (ActuatorFaults, issue 17): γ ×
  /// flow_gain, the supply pressure and β in eq. (4); a stuck spool (eq. 3's
  /// command becomes x_sp itself, so ẋ_sp = 0 exactly, while truth() still
  /// reports the command the valve was given); a stuck bypass (its command is
  /// `bypass_command` whatever set_bypass_command() asks).
  /// ActuatorCondition::nominal(params().actuator) is the plant as built, bit
  /// for bit. f_a goes onto the new ±P_s A_p at once. reset() keeps the
  /// condition. Real-time safe.
  void set_actuator_condition(const ActuatorCondition& c) noexcept;
  const ActuatorCondition& actuator_condition() const noexcept { return condition_; }
  /// The largest force the supply holds now, P_s A_p [N] (lower under a supply-pressure fault).
  double force_limit_n() const noexcept { return coeff_.force_limit; }

  /// Integrates up to the absolute time t_end_s with i_sv held. Callers that
  /// step on a fixed grid pass t_end = (k+1)·dt computed from the step index,
  /// so time is never accumulated and every process agrees on it bit for bit.
  void advance_to(double i_sv_m, double t_end_s);

  /// Ground truth at the current time (accelerations from the ODE right-hand side).
  PlantTruth truth() const;

  double t_s() const { return t_s_; }
  const PlantVector& state() const { return x_; }
  double x_v_m() const { return x_v_; }
  const PlantParams& params() const { return params_; }
  /// Number of RK4 sub-steps advance(dt_s) takes with the bypass closed.
  int substeps_for(double dt_s) const;
  /// Number of RK4 sub-steps advance(dt_s) takes with the bypass at or
  /// opening towards `opening` (the largest of now and the command).
  int substeps_with_bypass(double dt_s, double opening) const;

  /// The inner loop's instruction set (best_integrator_isa() by default).
  /// @throws std::invalid_argument if this CPU does not support `isa`.
  void set_integrator_isa(IntegratorIsa isa);
  IntegratorIsa integrator_isa() const { return isa_; }

 private:
  void project_onto_limits();
  /// advance_to's sub-steps for one PlantLayout.
  template <class Layout>
  void integrate(double i_sv_clipped_m, double t_end_s, int substeps);
  /// The same while the bypass is open or opening (textbook RK4, short sub-steps).
  template <class Layout>
  void integrate_with_bypass(double i_sv_clipped_m, double t_end_s, int substeps);

  PlantParams params_;
  PlantCoefficients coeff_;
  const road::Road* road_;
  PlantVector x_ = PlantVector::Zero();
  double x_v_ = 0.0;          ///< play operator memory (output at the last sub-step boundary)
  double t_s_ = 0.0;
  road::RoadPoint road_now_;  ///< road_->sample(t_s_), kept from the last sub-step
  /// The road at the sub-steps' middles and ends, a chunk at a time (Road::sample_substeps).
  static constexpr int kRoadChunk = 16;
  std::array<road::RoadPoint, kRoadChunk> road_mid_{};
  std::array<road::RoadPoint, kRoadChunk> road_end_{};
  double i_sv_applied_m_ = 0.0;
  double bypass_cmd_ = 0.0;      ///< held bypass command o_cmd (a stuck bypass's value)
  double bypass_request_ = 0.0;  ///< the last set_bypass_command(), before a stuck bypass overrides it
  ActuatorCondition condition_;  ///< set_actuator_condition()
  double bypass_opening_ = 0.0;  ///< bypass opening o
  /// substeps_for's last count and the band of intervals that give it (empty at first).
  struct SubstepBand {
    double lo_s = 0.0, hi_s = 0.0;
    int n = 1;
  };
  mutable SubstepBand substeps_band_;
  double base_step_s_;  ///< the longest sub-step: max_step_s, or shorter for the blow-off's rate
  IntegratorIsa isa_ = best_integrator_isa();
};

}  // namespace hil::model
