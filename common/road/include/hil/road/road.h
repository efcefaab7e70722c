#pragma once
/// @file road.h
/// Road profiles under the wheel: the interface, the parameter structs and the
/// factory.
///
/// A road is a deterministic function of scenario time t [s]:
///
///     t  ──►  Road::sample(t)  ──►  { z_r [m], ż_r [m/s] }
///
/// The plant's RK4 integrator samples it at sub-step times, so `sample` is a
/// pure function of t: const, no hidden state, safe to call from any number of
/// threads at once, no allocation, no throw. Everything that can fail (bad
/// parameters, an unreadable table) fails in `make_road` / the constructors,
/// with `std::invalid_argument` naming the key (or file:line) and why.
///
/// ż_r is the derivative of z_r wherever it exists. At a jump (eq. 38 road 1,
/// the step) ż_r is the one-sided derivative of the piece the instant belongs
/// to: the jump's impulse is not part of it (docs/model.md, §2 "Roads").
///
/// Configuration keys (all `road.<field>`, SI units in the name):
///
/// | type      | keys (default)                                                       |
/// |-----------|----------------------------------------------------------------------|
/// | paper1    | none: eq. (38) exactly                                               |
/// | step      | height_m (0.10), start_s (1.0)                                       |
/// | bump      | height_m (0.05), length_s (0.5), start_s (1.0)                       |
/// | sine      | amplitude_m (0.01), frequency_hz (1.0), phase_rad (0), start_s (0)   |
/// | iso8608   | iso_class (C), speed_mps (20) or speed_kmh, seed (1),                |
/// |           | duration_s (60), fade_in_s (0.5)                                     |
/// | table     | file (required): CSV of t,z_r, see table.h                           |
///
/// `road.speed_kmh` is an input alias only: it sets speed_mps = value / 3.6;
/// problems are reported against `road.speed_mps`.

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "hil/core/problems.h"

namespace hil::road {

/// Road height and its rate at one instant.
struct RoadPoint {
  double z_r_m = 0.0;     ///< road height z_r [m], positive up
  double dz_r_mps = 0.0;  ///< ż_r [m/s] (piecewise derivative, no impulses)
};

/// The instants at which the plant's RK4 integrator samples the road while it
/// advances from t_begin_s to t_end_s in n equal sub-steps of h = (t_end − t_begin)/n:
/// sub-step k starts at start_s(k), needs the road at mid_s(k) and end_s(k).
/// Times come from the step index, never accumulated (every process computes
/// the same doubles); the last end is t_end_s exactly.
struct SubstepGrid {
  SubstepGrid(double t_begin, double t_end, int substeps)
      : t_begin_s(t_begin), t_end_s(t_end), n(substeps), h_s((t_end - t_begin) / substeps) {}
  double t_begin_s;
  double t_end_s;
  int n;
  double h_s;  ///< (t_end − t_begin)/n, divided once

  double start_s(int k) const { return t_begin_s + h_s * k; }
  double mid_s(int k) const { return start_s(k) + 0.5 * h_s; }
  double end_s(int k) const { return k + 1 == n ? t_end_s : t_begin_s + h_s * (k + 1); }
};

/// A road profile as a pure function of time. Implementations are immutable
/// after construction; `sample` is thread-safe and real-time safe.
class Road {
 public:
  virtual ~Road() = default;
  /// z_r and ż_r at scenario time t_s [s]; any finite t_s (also negative).
  virtual RoadPoint sample(double t_s) const = 0;
  /// The road at the sample instants of sub-steps k_first … k_first + count − 1
  /// of `grid`: mid[j] at grid.mid_s(k_first + j), end[j] at grid.end_s(k_first + j).
  /// The default calls sample() at each instant. A road whose sample() is
  /// expensive may override it with an evaluation that agrees with sample()
  /// to a few ulp and exactly at grid.t_end_s (Paper1Road: one sin/cos pair
  /// per call instead of two per sub-step). Same guarantees as sample().
  virtual void sample_substeps(const SubstepGrid& grid, int k_first, int count, RoadPoint* mid,
                               RoadPoint* end) const;
  /// One line for logs and run headers, e.g. "step 0.1 m at t = 1 s".
  virtual std::string describe() const = 0;
};

/// One invalid parameter (key, offending value, why): the project-wide type.
using Problem = ::hil::Problem;

enum class RoadType : std::uint8_t { paper1, step, bump, sine, iso8608, table };

/// "paper1", "step", ... (the `road.type` spelling).
std::string_view to_string(RoadType type);
/// Inverse of to_string. @throws std::invalid_argument (key road.type) on an unknown name.
RoadType parse_road_type(std::string_view name);

/// Road 1 of the paper, eq. (38): no parameters.
struct Paper1Params {
  std::vector<Problem> validate() const { return {}; }
};

/// Step of `height_m` at `start_s`: z_r = 0 for t < start_s, height_m for t >= start_s;
/// ż_r = 0 everywhere (road 2 of the paper: 10 cm, time not given, 1 s by default).
struct StepParams {
  double height_m = 0.10;  ///< [m], finite, |h| <= 1
  double start_s = 1.0;    ///< [s], finite, >= 0
  std::vector<Problem> validate() const;
};

/// Cosine bump: z_r = h/2 (1 - cos(2π (t - t0)/T)) on [t0, t0 + T], else 0.
/// z_r and ż_r are continuous; z̈_r jumps at both ends.
struct BumpParams {
  double height_m = 0.05;  ///< h [m], finite, |h| <= 1
  double length_s = 0.5;   ///< T [s] the wheel takes to cross it, > 0, finite
  double start_s = 1.0;    ///< t0 [s], finite, >= 0
  std::vector<Problem> validate() const;
};

/// Sinusoid switched on at start_s: z_r = A sin(2π f (t - t0) + φ) for t >= t0, else 0.
/// With φ != 0 z_r jumps by A sin φ at t0 (ż_r carries no impulse).
struct SineParams {
  double amplitude_m = 0.01;  ///< A [m], finite, |A| <= 1
  double frequency_hz = 1.0;  ///< f [Hz], finite, 0 < f <= 1000
  double phase_rad = 0.0;     ///< φ [rad], finite
  double start_s = 0.0;       ///< t0 [s], finite, >= 0
  std::vector<Problem> validate() const;
};

/// ISO 8608 random road by sinusoid superposition (see iso8608.h for the method,
/// the number of bands and the measured cost).
struct Iso8608Params {
  char iso_class = 'C';       ///< 'A'..'H' (upper case), geometric-mean Gd(n0)
  double speed_mps = 20.0;    ///< vehicle speed v [m/s], 0 < v <= 100 (x = v t)
  std::uint64_t seed = 1;     ///< phases from std::mt19937_64(seed)
  double duration_s = 60.0;   ///< profile period L = max(v·duration, 1000 m)/v; 0 < d, v·d <= 100 km
  double fade_in_s = 0.5;     ///< raised-cosine fade-in [s], 0 = off, 0 <= fade <= duration
  std::vector<Problem> validate() const;
};

/// Measured road: CSV of t,z_r (see table.h for the format and the checks).
struct TableParams {
  std::string file;  ///< path as given (the config loader resolves it relative to the scenario)
  std::vector<Problem> validate() const;
};

/// The one parameter struct of hil_road: the type and the union of all types'
/// parameters. Only the block of the selected type is used and validated.
struct RoadParams {
  RoadType type = RoadType::paper1;
  Paper1Params paper1;
  StepParams step;
  BumpParams bump;
  SineParams sine;
  Iso8608Params iso8608;
  TableParams table;

  /// Every problem of the selected type's parameters (empty = valid).
  std::vector<Problem> validate() const;
};

/// The configuration keys the given type accepts, e.g. {"road.height_m", "road.start_s"}
/// for step ("road.type" itself is not listed; `road.speed_kmh` is, for iso8608).
std::vector<std::string> road_param_keys(RoadType type);

/// Set one parameter from its configuration text, for the YAML loader and
/// `--set road.key=value`. `road.type` selects the type (set it first: the other
/// keys are checked against the current type). Numbers are parsed in full
/// (no trailing text); ranges are left to validate().
/// @throws std::invalid_argument on an unknown key, a key the current type does
///         not take, or text that is not a number / class letter.
void set_road_param(RoadParams& params, std::string_view key, std::string_view value);

/// Build the selected road. Validates first.
/// @throws std::invalid_argument listing every problem ("key = value: why; ..."),
///         or naming file:line for a bad table.
std::unique_ptr<Road> make_road(const RoadParams& params);

/// Throws std::invalid_argument with every problem joined, prefixed by `what`;
/// does nothing if `problems` is empty. Shared by the constructors.
void throw_if_problems(const std::vector<Problem>& problems, std::string_view what);

/// Shortest round-trip text of a double ("0.1", "nan", "-inf"), for Problem::value.
std::string format_value(double v);

}  // namespace hil::road
