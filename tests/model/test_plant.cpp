// Plant tests against independent expectations: the exact matrix-exponential
// solution of the passive (linear) quarter car, its eigenvalues, the blocked
// actuator's closed-form solution, and the limits under random inputs.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <unsupported/Eigen/MatrixFunctions>
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "hil/model/quarter_car_plant.h"

namespace hil::model {
namespace {

/// A road held at a constant height (a step at t = 0⁻: no ż_r impulse).
class ConstantRoad final : public road::Road {
 public:
  explicit ConstantRoad(double z) : z_(z) {}
  road::RoadPoint sample(double) const override { return {z_, 0.0}; }
  std::string describe() const override { return "constant"; }

 private:
  double z_;
};

/// A rough road: sum of sines with large, fast content (for the limit tests).
class RoughRoad final : public road::Road {
 public:
  road::RoadPoint sample(double t) const override {
    const double z = 0.08 * std::sin(2 * std::numbers::pi * 1.3 * t) + 0.03 * std::sin(2 * std::numbers::pi * 11.0 * t) +
                     (std::fmod(t, 0.7) < 0.35 ? 0.05 : -0.05);
    const double dz = 0.08 * 2 * std::numbers::pi * 1.3 * std::cos(2 * std::numbers::pi * 1.3 * t) +
                      0.03 * 2 * std::numbers::pi * 11.0 * std::cos(2 * std::numbers::pi * 11.0 * t);
    return {z, dz};
  }
  std::string describe() const override { return "rough"; }
};

/// Passive quarter car ẋ = A x + B z_r for x = [z_s, ż_s, z_u, ż_u], constant road.
void passive_matrices(const VehicleParams& v, Eigen::Matrix4d& A, Eigen::Vector4d& B) {
  A.setZero();
  A(0, 1) = 1;
  A(1, 0) = -v.k_s_npm / v.m_s_kg;
  A(1, 1) = -v.b_s_nspm / v.m_s_kg;
  A(1, 2) = v.k_s_npm / v.m_s_kg;
  A(1, 3) = v.b_s_nspm / v.m_s_kg;
  A(2, 3) = 1;
  A(3, 0) = v.k_s_npm / v.m_u_kg;
  A(3, 1) = v.b_s_nspm / v.m_u_kg;
  A(3, 2) = -(v.k_s_npm + v.k_t_npm) / v.m_u_kg;
  A(3, 3) = -(v.b_s_nspm + v.b_t_nspm) / v.m_u_kg;
  B.setZero();
  B(3) = v.k_t_npm / v.m_u_kg;
}

PlantParams passive_params() {
  PlantParams p;
  p.actuator_active = false;
  return p;
}

TEST(QuarterCarPlant, PassiveMatchesMatrixExponentialSolution) {
  const PlantParams params = passive_params();
  Eigen::Matrix4d A;
  Eigen::Vector4d B;
  passive_matrices(params.vehicle, A, B);

  const double z_r = 0.05;
  ConstantRoad road(z_r);
  QuarterCarPlant plant(params, road);
  PlantVector x0 = PlantVector::Zero();
  x0[kZs] = 0.02;
  x0[kDzs] = -0.1;
  x0[kZu] = -0.01;
  x0[kDzu] = 0.3;
  plant.set_state(x0, 0.0);
  const Eigen::Vector4d y0(x0[kZs], x0[kDzs], x0[kZu], x0[kDzu]);

  const double dt = 1e-3;
  double worst_rel = 0.0;
  for (int k = 1; k <= 3000; ++k) {
    plant.advance(0.0, dt);
    if (k % 250 != 0) continue;
    const double t = k * dt;
    // x(t) = e^{At} x0 + A⁻¹ (e^{At} − I) B u  for a constant input u.
    const Eigen::Matrix4d eAt = (A * t).exp();
    const Eigen::Vector4d exact =
        eAt * y0 + A.fullPivLu().solve((eAt - Eigen::Matrix4d::Identity()) * B * z_r);
    const Eigen::Vector4d got(plant.state()[kZs], plant.state()[kDzs], plant.state()[kZu], plant.state()[kDzu]);
    const Eigen::Vector4d scale = exact.cwiseAbs().cwiseMax(Eigen::Vector4d::Constant(1e-3));
    const double rel = ((got - exact).cwiseAbs().cwiseQuotient(scale)).maxCoeff();
    worst_rel = std::max(worst_rel, rel);
  }
  EXPECT_LE(worst_rel, 1e-9);
}

TEST(QuarterCarPlant, ModalFrequenciesFromEigenvaluesAndFreeResponse) {
  // The modal frequencies of Table 1 (1.173 Hz body, 8.861 Hz wheel) are the
  // undamped coupled natural frequencies: eigenvalues of A with b_s = b_t = 0.
  PlantParams params = passive_params();
  params.vehicle.b_s_nspm = 0.0;
  params.vehicle.b_t_nspm = 0.0;
  Eigen::Matrix4d A;
  Eigen::Vector4d B;
  passive_matrices(params.vehicle, A, B);
  Eigen::EigenSolver<Eigen::Matrix4d> es(A);
  struct Mode {
    double hz;
    Eigen::Vector4d shape;
  };
  std::vector<Mode> modes;
  for (int i = 0; i < 4; ++i) {
    const auto lam = es.eigenvalues()[i];
    if (lam.imag() > 0) modes.push_back({lam.imag() / (2 * std::numbers::pi), es.eigenvectors().col(i).real()});
  }
  ASSERT_EQ(modes.size(), 2u);
  std::sort(modes.begin(), modes.end(), [](const Mode& a, const Mode& b) { return a.hz < b.hz; });
  EXPECT_NEAR(modes[0].hz, 1.173, 5e-4);
  EXPECT_NEAR(modes[1].hz, 8.861, 5e-4);

  // Free response of the plant released from each mode shape (displacements
  // only, at rest): a pure oscillation at that mode's frequency, measured from
  // the zero crossings of the dominant coordinate.
  ConstantRoad road(0.0);
  for (const Mode& m : modes) {
    QuarterCarPlant plant(params, road);
    // Real part of the eigenvector at phase 0: displacements of the mode, velocities 0.
    Eigen::Vector2d disp(m.shape[0], m.shape[2]);
    if (std::abs(disp[0]) < 1e-12 && std::abs(disp[1]) < 1e-12) disp = Eigen::Vector2d(m.shape[1], m.shape[3]);
    disp *= 0.01 / disp.cwiseAbs().maxCoeff();
    PlantVector x0 = PlantVector::Zero();
    x0[kZs] = disp[0];
    x0[kZu] = disp[1];
    plant.set_state(x0, 0.0);
    const Eigen::Index coord = std::abs(disp[0]) >= std::abs(disp[1]) ? kZs : kZu;
    std::vector<double> crossings;
    double prev = plant.state()[coord];
    const double dt = 1e-5;
    for (int k = 1; k <= 400000 && crossings.size() < 12; ++k) {
      plant.advance(0.0, dt);
      const double z = plant.state()[coord];
      if (prev < 0.0 && z >= 0.0) crossings.push_back((k - 1) * dt + dt * (-prev) / (z - prev));
      prev = z;
    }
    ASSERT_GE(crossings.size(), 4u);
    const double period = (crossings.back() - crossings.front()) / static_cast<double>(crossings.size() - 1);
    EXPECT_NEAR(1.0 / period, m.hz, 1e-4 * m.hz);
  }
}

TEST(QuarterCarPlant, StaticTyreLoad) {
  VehicleParams v;
  EXPECT_NEAR(v.static_tyre_load_n(), 2795.9, 0.05);
}

TEST(QuarterCarPlant, BlockedActuatorMatchesClosedFormWithoutLeakage) {
  // Body and wheel held still, β = 0, spool parked at x0 (i_sv = x0, no play):
  //   ḟ_a = c sqrt(P_s − f_a/A_p), c = γ A_p x0.
  // With u = sqrt(P_s − f_a/A_p): u̇ = −c/(2 A_p), so
  //   f_a(t) = A_p (P_s − (sqrt(P_s) − c t/(2 A_p))²)  until f_a reaches P_s A_p.
  PlantParams params;
  params.hold_mechanics = true;
  params.actuator.beta_per_s = 0.0;
  params.actuator.backlash_enabled = false;
  params.bypass.enabled = false;  // eq. (4) as printed: no blow-off below P_s (test_bypass.cpp has it)
  ConstantRoad road(0.0);
  QuarterCarPlant plant(params, road);
  const double x0 = 2e-5;
  PlantVector s = PlantVector::Zero();
  s[kXsp] = x0;
  plant.set_state(s, 0.0);
  const auto& a = params.actuator;
  const double c = a.gamma * a.A_p_m2 * x0;
  const double t_full = 2 * a.A_p_m2 * std::sqrt(a.P_s_pa) / c;  // when f_a reaches the limit
  double worst = 0.0;
  for (int k = 1; k * 1e-3 < 0.9 * t_full; ++k) {
    plant.advance(x0, 1e-3);
    const double t = k * 1e-3;
    const double u = std::sqrt(a.P_s_pa) - c * t / (2 * a.A_p_m2);
    const double exact = a.A_p_m2 * (a.P_s_pa - u * u);
    worst = std::max(worst, std::abs(plant.state()[kFa] - exact) / a.force_limit_n());
  }
  EXPECT_LE(worst, 1e-9);
  // Held open for long enough, the force settles at the supply limit, not beyond.
  for (int k = 0; k < 2000; ++k) plant.advance(x0, 1e-3);
  EXPECT_NEAR(plant.state()[kFa], a.force_limit_n(), 1e-6 * a.force_limit_n());
  EXPECT_LE(plant.state()[kFa], a.force_limit_n());
}

TEST(QuarterCarPlant, BlockedActuatorWithLeakageMatchesIndependentQuadrature) {
  // β > 0: t(f) = ∫₀^f dF / (c sqrt(P_s − F/A_p) − β F), evaluated by
  // composite Simpson quadrature, is a second method for the same ODE.
  PlantParams params;
  params.hold_mechanics = true;
  params.actuator.beta_per_s = 5.0;  // equilibrium force ≈ 2790 N: every level below is reached
  params.actuator.backlash_enabled = false;
  ConstantRoad road(0.0);
  QuarterCarPlant plant(params, road);
  const double x0 = 2e-5;
  PlantVector s = PlantVector::Zero();
  s[kXsp] = x0;
  plant.set_state(s, 0.0);
  const auto& a = params.actuator;
  const double c = a.gamma * a.A_p_m2 * x0;
  auto rate = [&](double f) { return c * std::sqrt(a.P_s_pa - f / a.A_p_m2) - a.beta_per_s * f; };
  auto time_to = [&](double f) {
    const int n = 20000;
    const double h = f / n;
    double sum = 1 / rate(0) + 1 / rate(f);
    for (int i = 1; i < n; ++i) sum += (i % 2 ? 4.0 : 2.0) / rate(i * h);
    return sum * h / 3;
  };
  // Advance to the times at which quadrature says f_a hits given levels.
  for (double level : {500.0, 1000.0, 1500.0, 2000.0}) {
    const double t = time_to(level);
    plant.reset(0.0);
    plant.set_state(s, 0.0);
    const int steps = static_cast<int>(t / 1e-4);
    for (int k = 0; k < steps; ++k) plant.advance(x0, 1e-4);
    plant.advance(x0, t - steps * 1e-4);
    EXPECT_NEAR(plant.state()[kFa], level, 1e-6 * level) << "level " << level;
  }
}

/// One advance the textbook way, as a second method for the integrator: classic
/// RK4 on plant_derivative() with Eigen vectors, the road sampled one instant at
/// a time, the play memory frozen within each sub-step, the spool's end stops
/// applied to each stage's rate (at a stop ẋ_sp may only point inwards), then
/// the limits projected (what quarter_car_plant.h documents). The plant
/// evaluates eq. (4) from the previous stage's parts, the road in chunks, and
/// leaves the spool's rate untested (it can only point inwards); this does none of that.
PlantVector textbook_advance(const PlantParams& p, const road::Road& road, PlantVector x, double& x_v, double t0,
                             double t1, double i_sv, int n) {
  const double h = (t1 - t0) / n;
  const double stroke = p.actuator.spool_stroke_m;
  const double limit = p.actuator.force_limit_n();
  for (int k = 0; k < n; ++k) {
    const double ta = t0 + h * k;
    const double tb = k + 1 == n ? t1 : t0 + h * (k + 1);
    const double tm = ta + 0.5 * h;
    const auto rate = [&](const PlantVector& at, double t) {
      PlantVector dx = plant_derivative(p, at, i_sv, road.sample(t), x_v);
      if ((at[kXsp] >= stroke && dx[kXsp] > 0.0) || (at[kXsp] <= -stroke && dx[kXsp] < 0.0)) dx[kXsp] = 0.0;
      return dx;
    };
    const PlantVector k1 = rate(x, ta);
    const PlantVector k2 = rate(x + 0.5 * h * k1, tm);
    const PlantVector k3 = rate(x + 0.5 * h * k2, tm);
    const PlantVector k4 = rate(x + h * k3, tb);
    x += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    x[kXsp] = std::clamp(x[kXsp], -stroke, stroke);
    x[kFa] = p.actuator_active ? std::clamp(x[kFa], -limit, limit) : 0.0;
    x_v = valve_opening_m(p.actuator, x_v, x[kXsp]);
  }
  return x;
}

TEST(QuarterCarPlant, IntegratorIsClassicRk4OverTheRightHandSide) {
  // Random states (force anywhere in ±P_s A_p, a tenth of them on a limit, a
  // tenth with the spool on an end stop),
  // commands beyond the stroke, every switch combination; one advance from each. Agreement to rounding: the arrangements differ
  // only in the order of floating-point operations.
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  RoughRoad road;
  int cases = 0;
  for (bool actuator : {true, false}) {
    for (bool backlash : {true, false}) {
      for (bool filter : {false, true}) {
        PlantParams p;
        p.actuator_active = actuator;
        p.actuator.backlash_enabled = backlash;
        p.road_filter.enabled = filter;
        QuarterCarPlant plant(p, road);
        const double limit = p.actuator.force_limit_n();
        const double stroke = p.actuator.spool_stroke_m;
        for (int c = 0; c < 400; ++c, ++cases) {
          PlantVector x;
          x << 0.1 * u(rng), 1.0 * u(rng), 0.05 * u(rng), 2.0 * u(rng), limit * u(rng), stroke * u(rng),
              0.05 * u(rng), 1.0 * u(rng);
          if (c % 10 == 0) x[kFa] = (c % 20 == 0 ? 1.0 : -1.0) * limit;
          if (c % 10 == 1) x[kXsp] = (c % 20 == 1 ? 1.0 : -1.0) * stroke;  // on an end stop
          if (!actuator) x[kFa] = 0.0;
          if (!filter) x[kZrf] = x[kDzrf] = 0.0;
          const double t0 = 7.0 * (0.5 + 0.5 * u(rng));
          const double i_sv = 2.0 * stroke * u(rng);
          // Mostly the rig's 1 ms (10 sub-steps, one road chunk); also 3 and 40
          // sub-steps (the road in chunks of 16, 16 and 8).
          const double dt = c % 7 == 3 ? 4e-3 : (c % 7 == 5 ? 2.5e-4 : 1e-3);
          const int n = plant.substeps_for(dt);
          plant.set_state(x, t0);
          double x_v = plant.x_v_m();
          const PlantVector expected = textbook_advance(p, road, x, x_v, t0, t0 + dt, i_sv, n);
          plant.advance_to(i_sv, t0 + dt);
          const PlantVector got = plant.state();
          const double scale[8] = {0.1, 1.0, 0.05, 2.0, limit, stroke, 0.05, 1.0};
          for (int i = 0; i < 8; ++i) {
            ASSERT_NEAR(got[i], expected[i], 1e-10 * scale[i])
                << "state " << i << " case " << c << " actuator " << actuator << " backlash " << backlash
                << " filter " << filter;
          }
          ASSERT_NEAR(plant.x_v_m(), x_v, 1e-10 * stroke);
        }
      }
    }
  }
  EXPECT_EQ(cases, 3200);
}

TEST(QuarterCarPlant, ForceLimitNeverExceededAndNoNanUnderRandomInputs) {
  std::mt19937_64 rng(42);
  RoughRoad road;
  for (bool backlash : {false, true}) {
    PlantParams params;
    params.actuator.backlash_enabled = backlash;
    QuarterCarPlant plant(params, road);
    std::uniform_real_distribution<double> cmd(-3e-3, 3e-3);  // beyond the stroke on purpose
    const double limit = params.actuator.force_limit_n();
    double i_sv = 0.0;
    for (int k = 0; k < 20000; ++k) {
      if (k % 7 == 0) i_sv = cmd(rng);
      plant.advance(i_sv, 1e-3);
      const PlantTruth t = plant.truth();
      ASSERT_TRUE(std::isfinite(t.f_a_n) && std::isfinite(t.z_s_m) && std::isfinite(t.ddz_s_mps2) &&
                  std::isfinite(t.x_sp_m) && std::isfinite(t.ddz_u_mps2))
          << "step " << k;
      ASSERT_LE(std::abs(t.f_a_n), limit) << "step " << k;
      ASSERT_LE(std::abs(t.x_sp_m), params.actuator.spool_stroke_m) << "step " << k;
    }
  }
}

/// A gentle sine road: the locked actuator's force stays below the relief limit.
class GentleRoad final : public road::Road {
 public:
  road::RoadPoint sample(double t) const override {
    const double w = 2 * std::numbers::pi * 1.3;
    return {0.01 * std::sin(w * t), 0.01 * w * std::cos(w * t)};
  }
  std::string describe() const override { return "gentle"; }
};

TEST(QuarterCarPlant, PassiveModeHasNoActuatorForceAndClosedValveLocks) {
  GentleRoad road;
  PlantParams passive = passive_params();
  QuarterCarPlant p(passive, road);
  PlantParams locked;  // actuator on, valve closed: the oil column is a stiff spring
  QuarterCarPlant l(locked, road);
  double max_travel_passive = 0.0;
  double max_travel_locked = 0.0;
  for (int k = 0; k < 3000; ++k) {
    p.advance(0.0, 1e-3);
    l.advance(0.0, 1e-3);
    EXPECT_EQ(p.truth().f_a_n, 0.0);
    max_travel_passive = std::max(max_travel_passive, std::abs(p.state()[kZs] - p.state()[kZu]));
    max_travel_locked = std::max(max_travel_locked, std::abs(l.state()[kZs] - l.state()[kZu]));
  }
  // k_oil = α A_p² ≈ 4.9e6 N/m vs k_s = 1.46e4 N/m: the locked suspension barely
  // moves (the leakage β lets it creep, so not exactly by the stiffness ratio).
  EXPECT_LT(max_travel_locked, 0.05 * max_travel_passive);
  EXPECT_LT(std::abs(l.truth().f_a_n), locked.actuator.force_limit_n());
}

TEST(QuarterCarPlant, SpoolLeavesAnEndStopTowardsTheCommandAndStaysForACommandBeyondIt) {
  // Eq. (3) under a held command from an end stop: x_sp(t) = i + (x0 − i) e^(−t/τ)
  // once the command points inwards; pinned at the stop when the command
  // (clipped to the stroke) points outwards. Checked against the exact solution
  // (RK4's error at h/τ = 0.003 is ~1e-14 of the stroke), so a spool that stuck
  // to its stop, or crossed it, fails.
  ConstantRoad road(0.0);
  PlantParams p;
  const double stroke = p.actuator.spool_stroke_m;
  const double tau = p.actuator.tau_s;
  for (const double side : {1.0, -1.0}) {
    QuarterCarPlant plant(p, road);
    PlantVector x = PlantVector::Zero();
    x[kXsp] = side * stroke;
    plant.set_state(x, 0.0);
    plant.advance(-side * 0.5 * stroke, 2e-3);  // inwards
    const double expected = -side * 0.5 * stroke + side * 1.5 * stroke * std::exp(-2e-3 / tau);
    EXPECT_NEAR(plant.state()[kXsp], expected, 1e-12 * stroke) << "side " << side;

    plant.set_state(x, 0.0);
    plant.advance(side * 3.0 * stroke, 2e-3);  // beyond the stop: clipped to it
    EXPECT_EQ(plant.state()[kXsp], side * stroke) << "side " << side;
  }
}

class IntegratorIsaBits : public ::testing::TestWithParam<IntegratorIsa> {};

TEST_P(IntegratorIsaBits, InnerLoopGivesTheBaselineBitsInEveryLayout) {
  // Every compilation of the integrator's loop (IntegratorIsa) must be the
  // same arithmetic as the baseline's: every state, bit for bit, at every
  // step, for each layout (actuator, road filter, held mechanics, play) on a
  // rough road under a command that hits both end stops. An FMA-contracted
  // build fails here.
  const IntegratorIsa isa = GetParam();
  if (!integrator_isa_supported(isa)) {
    GTEST_SKIP() << "this CPU has no " << to_string(isa) << ": that loop cannot run here";
  }
  RoughRoad road;
  int compared = 0;
  double largest_force_fraction = 0.0;
  for (const bool actuator : {false, true}) {
    for (const bool filter : {false, true}) {
      for (const bool hold : {false, true}) {
        for (const bool backlash : {false, true}) {
          PlantParams params;
          params.actuator_active = actuator;
          params.road_filter.enabled = filter;
          params.hold_mechanics = hold;
          params.actuator.backlash_enabled = backlash;
          QuarterCarPlant baseline(params, road);
          QuarterCarPlant other(params, road);
          baseline.set_integrator_isa(IntegratorIsa::baseline);
          other.set_integrator_isa(isa);
          ASSERT_EQ(baseline.integrator_isa(), IntegratorIsa::baseline);
          ASSERT_EQ(other.integrator_isa(), isa);
          std::mt19937_64 rng(7);
          std::uniform_real_distribution<double> cmd(-3e-3, 3e-3);  // beyond the stroke on purpose
          double i_sv = 0.0;
          for (int k = 0; k < 2000; ++k) {
            if (k % 5 == 0) i_sv = cmd(rng);
            baseline.advance(i_sv, 1e-3);
            other.advance(i_sv, 1e-3);
            for (int i = 0; i < 8; ++i) {
              ASSERT_EQ(std::bit_cast<std::uint64_t>(other.state()[i]),
                        std::bit_cast<std::uint64_t>(baseline.state()[i]))
                  << "state " << i << " step " << k << " actuator " << actuator << " filter " << filter << " hold "
                  << hold << " backlash " << backlash;
            }
            ASSERT_EQ(std::bit_cast<std::uint64_t>(other.x_v_m()), std::bit_cast<std::uint64_t>(baseline.x_v_m()));
            largest_force_fraction =
                std::max(largest_force_fraction, std::abs(baseline.state()[kFa]) / params.actuator.force_limit_n());
            ++compared;
          }
        }
      }
    }
  }
  EXPECT_EQ(compared, 16 * 2000);
  EXPECT_GT(largest_force_fraction, 0.99);  // the comparison reached the relief limit's neighbourhood
}

INSTANTIATE_TEST_SUITE_P(QuarterCarPlant, IntegratorIsaBits,
                         ::testing::Values(IntegratorIsa::avx, IntegratorIsa::avx512),
                         [](const ::testing::TestParamInfo<IntegratorIsa>& param_info) {
                           return std::string(to_string(param_info.param));
                         });

TEST(QuarterCarPlant, PlantRunsTheWidestInstructionSetTheCpuHas) {
  // avx512 over avx over baseline, as the CPU reports them (independently of
  // best_integrator_isa: __builtin_cpu_supports asked here directly).
#if defined(__x86_64__) && defined(__GNUC__)
  __builtin_cpu_init();
  const IntegratorIsa widest = __builtin_cpu_supports("avx512f") ? IntegratorIsa::avx512
                               : __builtin_cpu_supports("avx")   ? IntegratorIsa::avx
                                                                 : IntegratorIsa::baseline;
#else
  const IntegratorIsa widest = IntegratorIsa::baseline;
#endif
  EXPECT_EQ(best_integrator_isa(), widest);
  ConstantRoad road(0.0);
  EXPECT_EQ(QuarterCarPlant(PlantParams{}, road).integrator_isa(), widest);
  EXPECT_TRUE(integrator_isa_supported(IntegratorIsa::baseline));
  for (const IntegratorIsa isa : {IntegratorIsa::baseline, IntegratorIsa::avx, IntegratorIsa::avx512}) {
    QuarterCarPlant plant(PlantParams{}, road);
    if (integrator_isa_supported(isa)) {
      plant.set_integrator_isa(isa);
      EXPECT_EQ(plant.integrator_isa(), isa);
    } else {
      EXPECT_THROW(plant.set_integrator_isa(isa), std::invalid_argument) << to_string(isa);
    }
  }
}

TEST(QuarterCarPlant, SubstepCountRespectsMaximumStep) {
  ConstantRoad road(0.0);
  PlantParams params;
  QuarterCarPlant plant(params, road);
  EXPECT_EQ(plant.substeps_for(1e-3), 10);
  EXPECT_EQ(plant.substeps_for(1.05e-3), 11);
  EXPECT_EQ(plant.substeps_for(1e-5), 1);
}

TEST(QuarterCarPlant, SubstepCountFromItsCacheEqualsTheFormulaEverywhere) {
  // substeps_for keeps the last count for a band of intervals; every answer
  // must equal max(1, ceil(dt/h − 1e-9)) computed afresh, at and around each
  // band's edges (ulps apart), along fixed-rate grids (the simulator's
  // (k+1)·dt − k·dt) and in random order, for several maximum steps.
  ConstantRoad road(0.0);
  std::mt19937_64 rng(3);
  int checked = 0;
  for (const double h : {1e-4, 3e-5, 1e-3 / 3.0, 2.5e-4}) {
    PlantParams params;
    params.integrator.max_step_s = h;
    params.bypass.blow_off = false;  // its rate would shorten the longer steps (Bypass.* tests that)
    QuarterCarPlant plant(params, road);
    const auto formula = [h](double dt) { return std::max(1, static_cast<int>(std::ceil(dt / h - 1e-9))); };
    std::vector<double> dts;
    for (int n = 1; n <= 40; ++n) {
      for (const double edge : {(n + 1e-9) * h, (n - 1 + 1e-9) * h, n * h}) {
        double below = edge, above = edge;
        for (int u = 0; u < 4; ++u) {
          dts.push_back(below);
          dts.push_back(above);
          below = std::nextafter(below, 0.0);
          above = std::nextafter(above, 1.0);
        }
        dts.push_back(edge * (1.0 + 1e-12));
        dts.push_back(edge * (1.0 - 1e-12));
      }
    }
    for (const double rate_dt : {1e-3, 1.05e-3, 5e-4, 1e-3 / 3.0}) {
      for (int k = 0; k < 20000; ++k) dts.push_back(static_cast<double>(k + 1) * rate_dt - static_cast<double>(k) * rate_dt);
    }
    dts.insert(dts.end(), {0.0, -1e-3, 1e-12, h, 2 * h});
    const std::size_t ordered = dts.size();
    std::uniform_int_distribution<std::size_t> pick(0, ordered - 1);
    for (std::size_t i = 0; i < ordered; ++i) dts.push_back(dts[pick(rng)]);  // the same values, out of order
    for (const double dt : dts) {
      ASSERT_EQ(plant.substeps_for(dt), formula(dt)) << "dt " << dt << " h " << h;
      ++checked;
    }
  }
  EXPECT_GT(checked, 4 * 2 * 80000);
}

TEST(PlantParams, EveryInvalidValueIsNamed) {
  PlantParams p;
  p.vehicle.m_s_kg = -1;
  p.vehicle.k_t_npm = std::nan("");
  p.actuator.tau_s = 0;
  p.actuator.backlash_half_width_m = 2.0 * p.actuator.spool_stroke_m;
  p.integrator.max_step_s = 0;
  const Problems problems = p.validate();
  auto has = [&](const std::string& key) {
    return std::any_of(problems.begin(), problems.end(), [&](const Problem& q) { return q.key == key; });
  };
  EXPECT_TRUE(has("vehicle.m_s"));
  EXPECT_TRUE(has("vehicle.k_t"));
  EXPECT_TRUE(has("actuator.tau"));
  EXPECT_TRUE(has("actuator.backlash_half_width"));
  EXPECT_TRUE(has("sim.plant_step"));
  EXPECT_EQ(problems.size(), 5u);
  ConstantRoad road(0.0);
  EXPECT_THROW(QuarterCarPlant(p, road), ConfigError);
}

}  // namespace
}  // namespace hil::model
