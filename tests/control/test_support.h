#pragma once
// Test support for hil_control: local roads (hil_road is not needed) and an
// independent quarter car with an IDEAL actuator (f_a := f_d), integrated by
// its own RK4 so the force-loop tests do not depend on QuarterCarPlant.
#include <array>
#include <cmath>
#include <numbers>
#include <string>

#include "hil/core/signals.h"
#include "hil/model/plant_params.h"
#include "hil/road/road.h"

namespace hil::control::test {

/// Road held at a constant height (ż_r = 0).
class ConstantRoad final : public road::Road {
 public:
  explicit ConstantRoad(double z = 0.0) : z_(z) {}
  road::RoadPoint sample(double) const override { return {z_, 0.0}; }
  std::string describe() const override { return "constant"; }

 private:
  double z_;
};

/// z_r = A sin(2π f t).
class SineRoad final : public road::Road {
 public:
  SineRoad(double amplitude_m, double frequency_hz) : a_(amplitude_m), w_(2.0 * std::numbers::pi * frequency_hz) {}
  road::RoadPoint sample(double t) const override { return {a_ * std::sin(w_ * t), a_ * w_ * std::cos(w_ * t)}; }
  std::string describe() const override { return "sine"; }

 private:
  double a_, w_;
};

/// Cosine bump of height h and length L starting at t0 (continuous z_r, ż_r).
class BumpRoad final : public road::Road {
 public:
  BumpRoad(double h, double length_s, double t0) : h_(h), l_(length_s), t0_(t0) {}
  road::RoadPoint sample(double t) const override {
    if (t < t0_ || t > t0_ + l_) return {0.0, 0.0};
    const double w = 2.0 * std::numbers::pi / l_;
    return {0.5 * h_ * (1.0 - std::cos(w * (t - t0_))), 0.5 * h_ * w * std::sin(w * (t - t0_))};
  }
  std::string describe() const override { return "bump"; }

 private:
  double h_, l_, t0_;
};

/// Step of height h at t0 (ż_r = 0 everywhere: no impulse).
class StepRoad final : public road::Road {
 public:
  StepRoad(double h, double t0) : h_(h), t0_(t0) {}
  road::RoadPoint sample(double t) const override { return {t >= t0_ ? h_ : 0.0, 0.0}; }
  std::string describe() const override { return "step"; }

 private:
  double h_, t0_;
};

/// Road 1 of the paper, eq. (38): −0.05 sin t on [0.3, 1.8], 0.05 sin t on
/// [4.8, 6.3], else 0; it jumps at 0.3, 1.8, 4.8 s (ż_r without the impulses).
class Paper1Road final : public road::Road {
 public:
  road::RoadPoint sample(double t) const override {
    if (t >= 0.3 && t <= 1.8) return {-0.05 * std::sin(t), -0.05 * std::cos(t)};
    if (t >= 4.8 && t <= 6.3) return {0.05 * std::sin(t), 0.05 * std::cos(t)};
    return {0.0, 0.0};
  }
  std::string describe() const override { return "paper1"; }
};

/// Quarter car (eq. 1-2) with the actuator force prescribed as a ramp over each
/// controller period: f_a(t) = f0 + (t − t_k) df — exactly the demand the force
/// loop publishes (f_d[k], ḟ_d[k]), i.e. an ideal actuator f_a = f_d.
class IdealCar {
 public:
  using Y = std::array<double, 4>;  // z_s, ż_s, z_u, ż_u

  IdealCar(const model::VehicleParams& v, const road::Road& road) : v_(v), road_(&road) {}

  void set(const Y& y, double t) {
    y_ = y;
    t_ = t;
  }
  const Y& y() const { return y_; }
  double t() const { return t_; }

  /// Accelerations of body and wheel at (y, t) with actuator force f_a.
  std::array<double, 2> accel(const Y& y, double t, double f_a) const {
    const road::RoadPoint r = road_->sample(t);
    const double f_susp = v_.b_s_nspm * (y[1] - y[3]) + v_.k_s_npm * (y[0] - y[2]);
    const double f_tyre = v_.b_t_nspm * (r.dz_r_mps - y[3]) + v_.k_t_npm * (r.z_r_m - y[2]);
    return {(-f_susp + f_a) / v_.m_s_kg, (f_susp - f_a + f_tyre) / v_.m_u_kg};
  }

  /// The controllers' input at the current time, with f_a the force acting now.
  PlantState state(double f_a, std::uint64_t seq) const {
    const auto a = accel(y_, t_, f_a);
    PlantState s;
    s.stamp.frame_seq = seq;
    s.stamp.frame_stamp_ns = static_cast<std::int64_t>(std::llround(t_ * 1e9));
    s.t_s = t_;
    s.z_s_m = y_[0];
    s.dz_s_mps = y_[1];
    s.ddz_s_mps2 = a[0];
    s.z_u_m = y_[2];
    s.dz_u_mps = y_[3];
    s.ddz_u_mps2 = a[1];
    s.f_a_n = f_a;
    return s;
  }

  /// Advances by dt with f_a(t) = f0 + (t − t_now) df, RK4 with n sub-steps.
  void advance(double f0, double df, double dt, int n = 10) {
    const double h = dt / n;
    const double t_begin = t_;
    for (int i = 0; i < n; ++i) {
      const double t0 = t_begin + h * i;
      auto f = [&](const Y& y, double t) {
        const auto a = accel(y, t, f0 + (t - t_begin) * df);
        return Y{y[1], a[0], y[3], a[1]};
      };
      auto axpy = [](const Y& y, double s, const Y& k) {
        return Y{y[0] + s * k[0], y[1] + s * k[1], y[2] + s * k[2], y[3] + s * k[3]};
      };
      const Y k1 = f(y_, t0);
      const Y k2 = f(axpy(y_, 0.5 * h, k1), t0 + 0.5 * h);
      const Y k3 = f(axpy(y_, 0.5 * h, k2), t0 + 0.5 * h);
      const Y k4 = f(axpy(y_, h, k3), t0 + h);
      for (int j = 0; j < 4; ++j) y_[j] += h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]);
    }
    t_ = t_begin + dt;
  }

 private:
  model::VehicleParams v_;
  const road::Road* road_;
  Y y_{};
  double t_ = 0.0;
};

/// What a noiseless sensor chain hands the controllers: the plant's truth as PlantState.
inline PlantState state_from_truth(const PlantTruth& t, std::uint64_t seq) {
  PlantState s;
  s.stamp.frame_seq = seq;
  s.t_s = t.t_s;
  s.z_s_m = t.z_s_m;
  s.dz_s_mps = t.dz_s_mps;
  s.ddz_s_mps2 = t.ddz_s_mps2;
  s.z_u_m = t.z_u_m;
  s.dz_u_mps = t.dz_u_mps;
  s.ddz_u_mps2 = t.ddz_u_mps2;
  s.f_a_n = t.f_a_n;
  s.x_sp_m = t.x_sp_m;
  return s;
}

}  // namespace hil::control::test
