#pragma once
/// @file compare.h
/// Regression comparison: a session's recorded inputs are fed, frame by frame
/// in lockstep, to a live controller under test (a rig service started with a
/// rig file); its outputs are collected and compared with the recorded
/// outputs field by field under per-field tolerances.
///
///   for each frame k the session has an output of:
///     publish every recorded input needed by k not yet published
///       (plant_state k, force_demand k, ...; a gains set stamped j is needed by j + 1,
///        the frame from which the controllers apply it)
///     wait for the controller's output of frame k, compare every field
///
/// Controllers: `force` (inputs plant_state, gains; output force_demand),
/// `valve` (inputs plant_state, force_demand, gains; output valve_command), or
/// explicit topic lists. Gains: a session of a fixed-gain run holds only the
/// configuration's set (gains_seq 0, stamp 0), which belongs to the
/// configuration under test, so `auto` replays recorded gains only when some
/// set came from a tuner (gains_seq or stamp > 0).
///
/// A field passes when |replayed - recorded| <= abs + rel * |recorded| (NaN
/// equals NaN; text and booleans must be equal). The report names the first
/// difference (earliest frame) and the largest (by how many tolerances it
/// exceeds), per field the largest difference, frames missing an output.

#include <chrono>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "hil/recording/session.h"
#include "hil/recording/types.h"

namespace hil::transport {
class Participant;
}
namespace hil::rig {
struct RigConfig;
}

namespace hil::recording {

struct Tolerance {
  double abs = 0.0;
  double rel = 0.0;
};

/// "1e-6" (absolute) or "1e-6:1e-9" (absolute:relative). @throws std::invalid_argument
Tolerance parse_tolerance(const std::string& text);

struct CompareOptions {
  enum class Controller : std::uint8_t { force, valve, custom };
  enum class GainsMode : std::uint8_t { automatic, replay, skip };
  Controller controller = Controller::force;
  std::vector<std::string> inputs;      ///< custom (or extra) input topics
  std::vector<std::string> outputs;     ///< custom output topics
  std::string target_process;           ///< whose RigStatus to wait for ("" : the controller's role name)
  Tolerance default_tolerance{1e-9, 1e-9};
  std::map<std::string, Tolerance> tolerances;  ///< by field ("f_d_n") or topic:field ("hil/force_demand:s")
  std::vector<std::string> ignore;      ///< fields never compared (field or topic:field)
  GainsMode gains = GainsMode::automatic;
  std::chrono::milliseconds ready_timeout{30000};   ///< for the controller to report RUNNING
  std::chrono::milliseconds output_timeout{5000};   ///< per frame
  std::uint64_t max_frames = 0;                     ///< 0: all
  bool shutdown_target = true;                      ///< RigCommand SHUTDOWN to the target at the end
};

struct FieldDiff {
  std::string topic;
  std::string field;
  std::uint64_t frame = 0;
  std::string recorded;
  std::string replayed;
  double diff = 0.0;     ///< |replayed - recorded| (inf for text / boolean mismatches)
  double allowed = 0.0;  ///< abs + rel * |recorded|
  double excess() const noexcept;  ///< diff / allowed (inf if allowed == 0 and diff > 0)
};

struct FieldSummary {
  std::uint64_t compared = 0;
  std::uint64_t failed = 0;
  double max_diff = 0.0;
};

struct CompareReport {
  bool pass = false;
  std::string target;
  std::vector<std::string> inputs, outputs;
  std::uint64_t inputs_published = 0;
  std::uint64_t frames_expected = 0;
  std::uint64_t frames_compared = 0;
  std::uint64_t frames_missing = 0;   ///< no output from the controller within output_timeout
  std::uint64_t fields_compared = 0;
  std::uint64_t fields_failed = 0;
  std::optional<FieldDiff> first;     ///< earliest failing field
  std::optional<FieldDiff> largest;   ///< the worst one
  std::map<std::string, FieldSummary> fields;  ///< "topic:field"
  std::string error;                  ///< why the comparison could not run ("" if it ran)
  double wall_s = 0.0;

  std::string text() const;
  nlohmann::json json() const;
};

/// Compares one output sample (already flattened) with its recording; adds to `report`.
void compare_fields(const std::string& topic, std::uint64_t frame, const std::vector<Field>& recorded,
                    const std::vector<Field>& replayed, const CompareOptions& options, CompareReport& report);

/// Runs the comparison against a live controller on `participant`'s domain.
/// QoS: `rig`'s when given (else the session's). Never throws for a
/// controller that does not answer (report.error / frames_missing say so).
/// @throws UnknownTopicError, SessionError, std::invalid_argument for bad options
CompareReport run_compare(transport::Participant& participant, const SessionReader& session,
                          const rig::RigConfig* rig, const CompareOptions& options);

}  // namespace hil::recording
