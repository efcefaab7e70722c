#include "hil/control/gains.h"

#include <cmath>
#include <sstream>

namespace hil::control {
namespace {

constexpr std::array<GainField, kGainFieldCount> kAllFields{
    GainField::lambda1,   GainField::lambda2,   GainField::lambda3,   GainField::lambda4,  GainField::lambda5,
    GainField::eps_force, GainField::phi_force, GainField::eps_valve, GainField::phi_valve,
};

GainFault fault_of(double v) noexcept {
  if (!std::isfinite(v)) return GainFault::not_finite;
  if (!(v > 0.0)) return GainFault::not_positive;
  return GainFault::none;
}

const char* why(GainField field, GainFault fault) {
  if (fault == GainFault::not_finite) return "must be finite";
  switch (field) {
    case GainField::lambda1:
    case GainField::lambda2:
    case GainField::lambda3: return "must be > 0 (λ3 p² + λ2 p + λ1 Hurwitz, eq. 16)";
    case GainField::lambda4:
    case GainField::lambda5: return "must be > 0 (λ4 p + λ5 Hurwitz, eq. 27)";
    case GainField::eps_force:
    case GainField::eps_valve: return "must be > 0 (reaching condition ε > 0, eq. 25/34)";
    case GainField::phi_force:
    case GainField::phi_valve: return "must be > 0 (boundary-layer thickness)";
  }
  return "invalid";
}

}  // namespace

std::string_view gain_field_name(GainField field) noexcept {
  switch (field) {
    case GainField::lambda1: return "lambda1";
    case GainField::lambda2: return "lambda2";
    case GainField::lambda3: return "lambda3";
    case GainField::lambda4: return "lambda4";
    case GainField::lambda5: return "lambda5";
    case GainField::eps_force: return "eps_force";
    case GainField::phi_force: return "phi_force";
    case GainField::eps_valve: return "eps_valve";
    case GainField::phi_valve: return "phi_valve";
  }
  return "?";
}

double gain_value(const Gains& g, GainField field) noexcept {
  switch (field) {
    case GainField::lambda1: return g.lambda1;
    case GainField::lambda2: return g.lambda2;
    case GainField::lambda3: return g.lambda3;
    case GainField::lambda4: return g.lambda4;
    case GainField::lambda5: return g.lambda5;
    case GainField::eps_force: return g.eps_force;
    case GainField::phi_force: return g.phi_force;
    case GainField::eps_valve: return g.eps_valve;
    case GainField::phi_valve: return g.phi_valve;
  }
  return 0.0;
}

GainCheck check_gains(const Gains& gains) noexcept {
  for (GainField f : kAllFields) {
    const double v = gain_value(gains, f);
    const GainFault fault = fault_of(v);
    if (fault != GainFault::none) return {fault, f, v};
  }
  return {};
}

Problems validate_gains(const Gains& gains, const std::string& prefix) {
  Problems p;
  for (GainField f : kAllFields) {
    const double v = gain_value(gains, f);
    const GainFault fault = fault_of(v);
    require(p, fault == GainFault::none, prefix + "." + std::string(gain_field_name(f)), v, why(f, fault));
  }
  return p;
}

std::string describe(const GainCheck& check, const std::string& prefix) {
  if (check.ok()) return "gains ok";
  std::ostringstream os;
  os.precision(17);
  os << prefix << "." << gain_field_name(check.field) << " = " << check.value << ": " << why(check.field, check.fault);
  return os.str();
}

GainGuard::GainGuard(const Gains& initial) : gains_(initial) {
  throw_if_any(validate_gains(initial), "initial gains");
}

bool GainGuard::offer(const Gains& candidate) noexcept {
  const GainCheck check = check_gains(candidate);
  if (!check.ok()) {
    ++rejected_;
    last_rejection_ = check;
    last_rejected_seq_ = candidate.gains_seq;
    return false;
  }
  gains_ = candidate;
  ++accepted_;
  return true;
}

std::string GainGuard::last_rejection_message() const {
  if (rejected_ == 0) return "no gains rejected";
  std::ostringstream os;
  os << "gains set " << last_rejected_seq_ << " rejected (" << rejected_
     << " so far), last good set stays in force: " << describe(last_rejection_);
  return os.str();
}

Gains paper_initial_gains() {
  Gains g;
  g.lambda1 = 1.0;
  g.lambda2 = 6.0;
  g.lambda3 = 6.0;
  g.lambda4 = 10.0;
  g.lambda5 = 0.2;
  g.eps_force = 20.0;
  g.phi_force = 0.3;
  g.eps_valve = 20.0;
  g.phi_valve = 0.3;
  return g;
}

Gains recommended_fixed_gains() {
  Gains g;
  // Force loop: s = 25 z_s + 10 ż_s + z̈_s, i.e. (p + 5)² on the surface.
  g.lambda1 = 25.0;
  g.lambda2 = 10.0;
  g.lambda3 = 1.0;
  g.eps_force = 20.0;
  g.phi_force = 1.0;
  // Valve loop: s_f = (ḟ_a − ḟ_d) + 10 (f_a − f_d) [N/s].
  g.lambda4 = 1.0;
  g.lambda5 = 10.0;
  g.eps_valve = 1.0e5;
  g.phi_valve = 500.0;
  return g;
}

}  // namespace hil::control
