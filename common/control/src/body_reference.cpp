#include "hil/control/body_reference.h"

#include <cmath>
#include <numbers>

namespace hil::control {

std::string_view to_string(ReferenceMode mode) {
  switch (mode) {
    case ReferenceMode::paper: return "paper";
    case ReferenceMode::road_following: return "road_following";
  }
  return "?";
}

ReferenceMode parse_reference_mode(std::string_view text, const std::string& key) {
  if (text == "paper") return ReferenceMode::paper;
  if (text == "road_following") return ReferenceMode::road_following;
  throw ConfigError(Problems{{key, std::string(text), "must be 'paper' or 'road_following'"}}, "control parameters");
}

Problems ReferenceParams::validate(const std::string& prefix, double period_s) const {
  Problems p;
  require(p, std::isfinite(corner_hz) && corner_hz > 0.0 && corner_hz <= 10.0 && !(corner_hz * 20.0 * period_s > 1.0),
          prefix + ".corner_hz", corner_hz, "road-following corner must be in (0, 10] Hz and at most 1/(20 T)");
  return p;
}

BodyReference::BodyReference(const ReferenceParams& params, double period_s) : params_(params) {
  w_ = 2.0 * std::numbers::pi * params.corner_hz;
  w2_ = w_ * w_;
  const double wT = w_ * period_s;
  const double e = std::exp(-wT);
  phi11_ = e * (1.0 + wT);
  phi12_ = e * period_s;
  phi21_ = -e * w2_ * period_s;
  phi22_ = e * (1.0 - wT);
  gamma1_ = 1.0 - phi11_;
  gamma2_ = -phi21_;
}

ReferenceSample BodyReference::sample(double z_u_m, double dz_u_mps, double ddz_u_mps2) noexcept {
  if (!active()) return {};
  if (!started_) {
    r_ = z_u_m;
    dr_ = 0.0;
    started_ = true;
  }
  ReferenceSample s;
  s.r = r_;
  s.dr = dr_;
  s.ddr = w2_ * (z_u_m - r_) - 2.0 * w_ * dr_;
  s.d3r = w2_ * (dz_u_mps - s.dr) - 2.0 * w_ * s.ddr;
  s.d4r = w2_ * (ddz_u_mps2 - s.ddr) - 2.0 * w_ * s.d3r;
  return s;
}

double BodyReference::fifth_derivative(const ReferenceSample& r, double dddz_u_mps3) const noexcept {
  if (!active()) return 0.0;
  return w2_ * (dddz_u_mps3 - r.d3r) - 2.0 * w_ * r.d4r;
}

void BodyReference::advance(double z_u_m) noexcept {
  if (!active() || !started_) return;
  const double r = phi11_ * r_ + phi12_ * dr_ + gamma1_ * z_u_m;
  const double dr = phi21_ * r_ + phi22_ * dr_ + gamma2_ * z_u_m;
  r_ = r;
  dr_ = dr;
}

}  // namespace hil::control
