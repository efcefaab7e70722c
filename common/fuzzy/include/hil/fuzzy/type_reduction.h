#pragma once
/// @file type_reduction.h
/// Interval type reduction, eq. (13): the centroid endpoints y_l, y_r of an
/// interval type-2 set given by N points y_1 <= ... <= y_N with interval
/// weights [w_lower_i, w_upper_i].
///
///   y_l = min over weights of sum(w_i y_i)/sum(w_i)
///       = (sum_{i<=L} w_upper_i y_i + sum_{i>L} w_lower_i y_i) / (same with y_i -> 1)
///   y_r = max over weights of sum(w_i y_i)/sum(w_i)
///       = (sum_{i<=R} w_lower_i y_i + sum_{i>R} w_upper_i y_i) / (same with y_i -> 1)
///
/// L and R are the switch points (1-based counts of leading, smallest-y
/// elements). They are computed by the algorithm, never guessed:
///
/// - km_*:    Karnik–Mendel, start from the mid weights, iterate the switch
///            point until it is consistent (<= N+1 iterations).
/// - ekm_*:   Enhanced KM (Wu & Mendel 2009): starts at round(N/2.4) (left) and
///            round(N/1.7) (right) and updates the sums incrementally.
/// - eiasc_*: Enhanced iterative algorithm with stop condition (Wu & Nie 2011):
///            starts from all-lower weights and moves the switch one element per
///            step; usually the fastest for the small N of a controller.
///
/// All three return the same y_l, y_r (up to rounding, ~1e-15 relative); tests
/// compare them with brute-force enumeration of every switch point.
///
/// Preconditions (the network guarantees them; callers must too):
/// - y sorted ascending, finite;
/// - 0 <= w_lower_i <= w_upper_i, finite;
/// - sum(w_lower) > 0, so every candidate denominator is positive.
/// Non-finite input still terminates (iteration counts are bounded) but the
/// value is meaningless.
///
/// Switch-point convention: for N >= 2, L and R are in [1, N-1] (y_1 always
/// takes its upper weight for y_l, y_N its upper weight for y_r). For N == 1,
/// y_l = y_r = y_1 and L = R = 1.
///
/// Real-time: no allocation, no exception; O(N) per iteration.

#include <cstddef>
#include <span>

namespace hil::fuzzy {

/// Which reducer the network uses. All give the same result; they differ in speed.
enum class Reducer { km, ekm, eiasc };

/// One centroid endpoint and the switch point that produced it.
struct Endpoint {
  double value = 0.0;            ///< y_l or y_r, in the units of y
  std::size_t switch_point = 0;  ///< L (left) or R (right), see the convention above
  std::size_t iterations = 0;    ///< algorithm iterations used (for benchmarks / diagnostics)
};

/// The KM formula at a given left switch point L (0 <= L <= N): upper weights for the first L.
[[nodiscard]] double left_value_at(std::span<const double> y, std::span<const double> w_lower,
                                   std::span<const double> w_upper, std::size_t L) noexcept;
/// The KM formula at a given right switch point R (0 <= R <= N): lower weights for the first R.
[[nodiscard]] double right_value_at(std::span<const double> y, std::span<const double> w_lower,
                                    std::span<const double> w_upper, std::size_t R) noexcept;

[[nodiscard]] Endpoint km_left(std::span<const double> y, std::span<const double> w_lower,
                               std::span<const double> w_upper) noexcept;
[[nodiscard]] Endpoint km_right(std::span<const double> y, std::span<const double> w_lower,
                                std::span<const double> w_upper) noexcept;
[[nodiscard]] Endpoint ekm_left(std::span<const double> y, std::span<const double> w_lower,
                                std::span<const double> w_upper) noexcept;
[[nodiscard]] Endpoint ekm_right(std::span<const double> y, std::span<const double> w_lower,
                                 std::span<const double> w_upper) noexcept;
[[nodiscard]] Endpoint eiasc_left(std::span<const double> y, std::span<const double> w_lower,
                                  std::span<const double> w_upper) noexcept;
[[nodiscard]] Endpoint eiasc_right(std::span<const double> y, std::span<const double> w_lower,
                                   std::span<const double> w_upper) noexcept;

/// Dispatch on the reducer kind (a switch, no virtual call).
[[nodiscard]] Endpoint reduce_left(Reducer reducer, std::span<const double> y,
                                   std::span<const double> w_lower,
                                   std::span<const double> w_upper) noexcept;
[[nodiscard]] Endpoint reduce_right(Reducer reducer, std::span<const double> y,
                                    std::span<const double> w_lower,
                                    std::span<const double> w_upper) noexcept;

/// "km", "ekm", "eiasc".
[[nodiscard]] const char* to_string(Reducer reducer) noexcept;
/// Parses "km", "ekm", "eiasc"; returns false (and leaves `out`) on anything else.
[[nodiscard]] bool parse_reducer(const char* text, Reducer& out) noexcept;

}  // namespace hil::fuzzy
