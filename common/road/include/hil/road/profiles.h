#pragma once
/// @file profiles.h
/// The analytic roads: road 1 of the paper (eq. 38), step (road 2), cosine bump
/// and switched-on sine. Each is immutable, its `sample` pure, const,
/// thread-safe, allocation- and exception-free. Constructors validate their
/// parameters and throw std::invalid_argument naming the key and why.

#include <string>

#include "hil/road/road.h"

namespace hil::road {

/// Road 1, eq. (38), exactly as printed, over all t:
///
///   z_r(t) = -0.05 sin t   for 0.3 <= t <= 1.8
///             0.05 sin t   for 4.8 <= t <= 6.3
///             0            otherwise
///
/// ż_r is the piecewise derivative (∓0.05 cos t inside the pieces, 0 outside).
/// Both ends of each piece are closed, so z_r(0.3) = -0.05 sin 0.3. It jumps at
/// t = 0.3 (by -1.48 cm), 1.8 (+4.87 cm), 4.8 (-4.98 cm) and 6.3 (-0.84 mm,
/// from z_r(6.3) = +0.84 mm to 0).
class Paper1Road final : public Road {
 public:
  static constexpr double kAmplitudeM = 0.05;
  static constexpr double kPiece1StartS = 0.3;
  static constexpr double kPiece1EndS = 1.8;
  static constexpr double kPiece2StartS = 4.8;
  static constexpr double kPiece2EndS = 6.3;

  Paper1Road() = default;
  RoadPoint sample(double t_s) const override;
  /// sin and cos at the chunk's last instant (as sample() has them: exact at
  /// grid.t_end_s), then rotated back by h/2 from instant to instant (≤ 2·count
  /// rotations of ≈ 1 ulp each; the error bound is tested); zeros outside the pieces.
  void sample_substeps(const SubstepGrid& grid, int k_first, int count, RoadPoint* mid,
                       RoadPoint* end) const override;
  std::string describe() const override;
};

/// Step: z_r = height for t >= start_s, else 0; ż_r = 0 (see StepParams).
class StepRoad final : public Road {
 public:
  explicit StepRoad(const StepParams& params);  ///< @throws std::invalid_argument
  RoadPoint sample(double t_s) const override;
  std::string describe() const override;

 private:
  StepParams p_;
};

/// Cosine bump h/2 (1 - cos(2π (t - t0)/T)) on [t0, t0 + T] (see BumpParams):
/// peak h at t0 + T/2, area h T / 2.
class BumpRoad final : public Road {
 public:
  explicit BumpRoad(const BumpParams& params);  ///< @throws std::invalid_argument
  RoadPoint sample(double t_s) const override;
  std::string describe() const override;

 private:
  BumpParams p_;
  double omega_rps_ = 0.0;  ///< 2π / T
};

/// A sin(2π f (t - t0) + φ) for t >= t0, else 0 (see SineParams).
class SineRoad final : public Road {
 public:
  explicit SineRoad(const SineParams& params);  ///< @throws std::invalid_argument
  RoadPoint sample(double t_s) const override;
  std::string describe() const override;

 private:
  SineParams p_;
  double omega_rps_ = 0.0;  ///< 2π f
};

}  // namespace hil::road
