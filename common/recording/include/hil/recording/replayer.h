#pragma once
/// @file replayer.h
/// Replayer: publishes a session's messages again with their original timing
/// (the intervals between their reception times at the recorder), scaled by
/// a rate factor or as fast as possible, over a time window, looped, for a
/// topic selection with remapping; every sample keeps its original source
/// timestamp (write_w_timestamp), so readers see the times of the recorded run.
///
/// Timing: message i is due at t0 + (reception_i - window_start) / rate on
/// the steady clock; the publisher sleeps (absolute clock_nanosleep) until
/// `spin` before that and busy-waits the rest. A prefetch thread reads the
/// file ahead (bounded), so SQLite never runs on the publishing path.
///
/// Control (ReplayControl, from any thread): pause, resume (the schedule
/// continues from where it paused), step (publish the next message while
/// paused), stop.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "hil/recording/session.h"
#include "hil/recording/types.h"
#include "hil/transport/qos.h"

namespace hil::transport {
class Participant;
}

namespace hil::recording {

/// Heartbeat period [s] of a replay writer whose QoS sets none (as the rig's topics).
inline constexpr double kReplayHeartbeatPeriod_s = 0.1;

struct ReplayOptions {
  double rate = 1.0;                          ///< > 0: 2 = twice as fast
  bool as_fast_as_possible = false;           ///< ignore the timing
  std::optional<double> start_offset_s;       ///< window start after the first message [s]
  std::optional<double> end_offset_s;         ///< window end after the first message [s]
  int loops = 1;                              ///< times through the window; 0: until stopped
  std::vector<std::string> topics;            ///< names or rig keys; empty: every topic of a known type
  std::map<std::string, std::string> remap;   ///< recorded name -> published name
  /// Per recorded name; default: the session's. A reliable writer whose QoS
  /// sets no heartbeat period gets kReplayHeartbeatPeriod_s (the rig's own
  /// default), not Fast DDS's 3 s: a burst that overflows a socket buffer
  /// (--fast) is repaired in a tenth of a second, before the replay ends.
  std::map<std::string, transport::QosConfig> qos;
  bool start_paused = false;
  std::chrono::microseconds spin{300};        ///< busy-wait before each due time
  std::size_t prefetch = 16384;               ///< messages read ahead
  /// 1..99: run the publishing thread SCHED_FIFO at this priority during run()
  /// (needs CAP_SYS_NICE / an rtprio limit; refused: a warning, normal scheduling); 0: no change.
  int realtime_priority = 0;
};

/// Thread-safe control of a running replay.
class ReplayControl {
 public:
  void pause() noexcept { paused_.store(true); }
  void resume() noexcept { paused_.store(false); }
  /// Publishes `n` more messages while paused.
  void step(int n = 1) noexcept { steps_.fetch_add(n); }
  void stop() noexcept { stop_.store(true); }
  bool paused() const noexcept { return paused_.load(); }
  bool stopped() const noexcept { return stop_.load(); }

 private:
  friend class Replayer;
  std::atomic<bool> paused_{false};
  std::atomic<int> steps_{0};
  std::atomic<bool> stop_{false};
};

struct ReplayStats {
  std::uint64_t published = 0;
  std::uint64_t failed = 0;        ///< samples that did not decode or DDS refused
  int loops = 0;                   ///< completed passes through the window
  double wall_s = 0.0;
  double window_s = 0.0;           ///< recorded span of the window
  /// Publish time minus due time [ns] (timed replay only).
  std::int64_t late_p50_ns = 0, late_p99_ns = 0, late_max_ns = 0;
  /// |published interval - recorded interval / rate| between consecutive messages [ns].
  std::int64_t interval_err_p50_ns = 0, interval_err_p99_ns = 0, interval_err_max_ns = 0;
  bool realtime = false;           ///< the publishing thread ran SCHED_FIFO
};

class Replayer {
 public:
  /// Creates one writer per selected topic (remapped names).
  /// @throws UnknownTopicError for a selected topic the session lacks
  /// @throws std::invalid_argument for a topic whose type this build does not know, bad options
  Replayer(transport::Participant& participant, const SessionReader& session, ReplayOptions options);
  ~Replayer();
  Replayer(const Replayer&) = delete;
  Replayer& operator=(const Replayer&) = delete;

  /// Waits until every writer has at least `readers` matched readers.
  bool wait_for_readers(std::int32_t readers, std::chrono::nanoseconds timeout) const;
  /// Published topic names (after remapping), in the session's topic order.
  std::vector<std::string> published_topics() const;

  /// Publishes the window `loops` times (or until control.stop()). Blocks.
  /// @param on_message  called after each publish (index in the pass, published name)
  ReplayStats run(ReplayControl& control,
                  const std::function<void(std::uint64_t, const std::string&)>& on_message = {});

  /// Waits until every reliable reader acknowledged everything. @return false on timeout
  bool wait_acknowledged(std::chrono::nanoseconds timeout);

 private:
  struct Out {
    std::int64_t topic_id;
    std::string name;
    std::unique_ptr<ReplayWriter> writer;
  };
  transport::Participant& participant_;
  const SessionReader& session_;
  ReplayOptions options_;
  std::vector<Out> outs_;
  std::map<std::int64_t, std::size_t> out_of_topic_;
  std::int64_t window_start_ = 0;
  std::int64_t window_end_ = 0;
};

}  // namespace hil::recording
