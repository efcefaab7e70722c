#pragma once
/// @file run_join.h
/// A recorded session joined back into `hil sim`'s run rows (the run CSV),
/// per frame_seq, by the rule hil::rig::RunCollector applies live:
///
///   row k = run::make_row(plant_truth k, plant_state k, force_demand k, valve_command k, gains in force at k)
///
/// gains in force at k: a control::GainGuard started with the scenario's
/// controller.gains (the session's `initial_gains`), offered every recorded
/// hil/gains set stamped < k in arrival order (rig::GainsInbox, the
/// controllers' own rule); in type1/type2 row k >= 1 needs the set stamped
/// k - 1. passive / open_loop rows carry hil::Gains{}. safe_state is 1 from
/// the frame at which the plant's RigStatus said PROCESS_SAFE_STATE until it
/// said another state. The first sample of a topic per frame counts (later
/// ones are duplicates); a frame missing a part is counted incomplete and
/// left out.
///
/// NOTE: this repeats RunCollector's join for samples read from a file
/// (RunCollector reads DDS and exposes no join of its own); GainGuard and
/// GainsInbox, the rule itself, are the rig library's.

#include <cstdint>
#include <functional>
#include <string>

#include "hil/core/signals.h"
#include "hil/recording/session.h"
#include "hil/recording/undecodable.h"
#include "hil/run/run_row.h"

namespace hil::recording {

struct JoinParams {
  bool cascade = true;          ///< fixed/type1/type2: rows carry the gains in force
  bool tuned = false;           ///< type1/type2: row k needs the set stamped k-1
  Gains initial{};              ///< the scenario's controller.gains
  std::string plant_process = "plant";
  std::uint64_t expected_rows = 0;  ///< the scenario's steps; 0: up to the newest frame recorded
};

/// From the session's metadata (recorded with --rig); without it: cascade
/// if any gains were recorded, tuned if a set is stamped beyond frame 0,
/// the first recorded set as the initial one.
JoinParams join_params(const SessionReader& session);

struct JoinCounts {
  std::uint64_t rows = 0;
  std::uint64_t incomplete = 0;   ///< frames missing a part (not in the output)
  std::uint64_t duplicates = 0;   ///< a second sample of a topic for a frame (ignored)
  std::uint64_t gains_sets = 0;
  UndecodableLog undecodable;     ///< messages whose bytes did not decode (left out)
};

/// Calls `sink` with every complete row in frame order.
/// @throws UnknownTopicError if the session lacks one of the four per-frame topics
/// @throws SessionError if the file is corrupt
JoinCounts join_run(const SessionReader& session, const JoinParams& params,
                    const std::function<void(const run::RunRow&)>& sink);

}  // namespace hil::recording
