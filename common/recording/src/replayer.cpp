#include "hil/recording/replayer.h"

#include "hil/core/percentile.h"

#include <pthread.h>
#include <sched.h>
#include <spdlog/spdlog.h>
#include <time.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <stdexcept>
#include <thread>

#include <nlohmann/json.hpp>

namespace hil::recording {

namespace {

using Clock = std::chrono::steady_clock;

std::int64_t now_ns() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

void sleep_until_ns(std::int64_t t) noexcept {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(t / 1'000'000'000);
  ts.tv_nsec = static_cast<long>(t % 1'000'000'000);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

struct Item {
  std::size_t out = 0;
  std::int64_t time_ns = 0;    // reception time at the recorder
  std::int64_t source_ns = 0;
  std::vector<std::uint8_t> data;
  bool end_of_pass = false;
};

/// Reads the window ahead on its own thread (SQLite off the publishing path).
class Prefetcher {
 public:
  Prefetcher(const SessionReader& session, SessionReader::Range range, const std::map<std::int64_t, std::size_t>& outs,
             std::size_t capacity, int loops)
      : capacity_(std::max<std::size_t>(capacity, 16)) {
    thread_ = std::thread([this, &session, range = std::move(range), &outs, loops] {
      try {
        for (int pass = 0; loops == 0 || pass < loops; ++pass) {
          std::uint64_t n = 0;
          session.for_each_message(range, [&](const MessageRecord& m) {
            const auto it = outs.find(m.topic_id);
            if (it == outs.end()) return true;
            Item item;
            item.out = it->second;
            item.time_ns = m.reception_ns;
            item.source_ns = m.source_ns;
            item.data.assign(m.data.begin(), m.data.end());
            ++n;
            return push(std::move(item));
          });
          Item end;
          end.end_of_pass = true;
          if (!push(std::move(end)) || n == 0) break;
        }
      } catch (const std::exception& e) {
        std::lock_guard<std::mutex> lock(mutex_);
        error_ = e.what();
      }
      std::lock_guard<std::mutex> lock(mutex_);
      done_ = true;
      cv_.notify_all();
    });
  }
  ~Prefetcher() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      cancel_ = true;
    }
    cv_.notify_all();
    thread_.join();
  }

  /// @return false when everything was handed out
  bool pop(Item& out) {
    std::unique_lock<std::mutex> lock(mutex_);
    cv_.wait(lock, [&] { return !q_.empty() || done_; });
    if (q_.empty()) {
      if (!error_.empty()) throw SessionError(error_);
      return false;
    }
    out = std::move(q_.front());
    q_.pop_front();
    cv_.notify_all();
    return true;
  }

 private:
  bool push(Item&& item) {
    std::unique_lock<std::mutex> lock(mutex_);
    cv_.wait(lock, [&] { return q_.size() < capacity_ || cancel_; });
    if (cancel_) return false;
    q_.push_back(std::move(item));
    cv_.notify_all();
    return true;
  }

  std::size_t capacity_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<Item> q_;
  bool done_ = false;
  bool cancel_ = false;
  std::string error_;
  std::thread thread_;
};


}  // namespace

Replayer::Replayer(transport::Participant& participant, const SessionReader& session, ReplayOptions options)
    : participant_(participant), session_(session), options_(std::move(options)) {
  if (!(options_.rate > 0.0)) throw std::invalid_argument("replay rate must be > 0");
  if (options_.loops < 0) throw std::invalid_argument("replay loops must be >= 0 (0: until stopped)");
  std::vector<const TopicRecord*> chosen;
  if (options_.topics.empty()) {
    for (const auto& t : session.topics()) {
      if (t.type != nullptr) chosen.push_back(&t);
    }
  } else {
    for (const auto& n : options_.topics) chosen.push_back(&session.topic(n));
  }
  for (const auto& [from, to] : options_.remap) {
    bool found = false;
    for (const auto* t : chosen) found = found || t->name == from || session.find_topic(from) == t;
    if (!found) throw UnknownTopicError(session.path() + ": --remap " + from + ":=" + to + ": no such topic selected");
  }
  for (const auto* t : chosen) {
    if (t->type == nullptr) {
      throw std::invalid_argument(session.path() + ": topic " + t->name + " has type " + t->type_name +
                                  ", which this build cannot publish");
    }
    std::string name = t->name;
    for (const auto& [from, to] : options_.remap) {
      if (from == t->name || session.find_topic(from) == t) name = to;
    }
    transport::QosConfig q;
    if (const auto it = options_.qos.find(t->name); it != options_.qos.end()) {
      q = it->second;
    } else {
      q = qos_from_json(nlohmann::json::parse(t->qos_json));
    }
    if (!q.heartbeat_period_s) q.heartbeat_period_s = kReplayHeartbeatPeriod_s;
    out_of_topic_[t->id] = outs_.size();
    outs_.push_back({t->id, name, make_replay_writer(*t->type, participant_, name, q)});
  }
  if (outs_.empty()) throw std::invalid_argument(session.path() + ": nothing to replay");

  SessionReader::Range all;
  for (const auto& o : outs_) all.topic_ids.push_back(o.topic_id);
  std::int64_t first = 0, last = 0;
  bool any = false;
  // First and last reception time of the selected topics (cheap with the index).
  session.for_each_message(all, [&](const MessageRecord& m) {
    first = m.reception_ns;
    any = true;
    return false;
  });
  if (!any) throw std::invalid_argument(session.path() + ": the selected topics have no messages");
  last = session.time_range().second;
  window_start_ = first + static_cast<std::int64_t>(options_.start_offset_s.value_or(0.0) * 1e9);
  window_end_ = options_.end_offset_s ? first + static_cast<std::int64_t>(*options_.end_offset_s * 1e9) : last;
  if (window_end_ < window_start_) throw std::invalid_argument("replay window: the end is before the start");
}

Replayer::~Replayer() = default;

bool Replayer::wait_for_readers(std::int32_t readers, std::chrono::nanoseconds timeout) const {
  const auto deadline = Clock::now() + timeout;
  for (const auto& o : outs_) {
    const auto left = std::max<std::chrono::nanoseconds>(std::chrono::nanoseconds(0), deadline - Clock::now());
    if (!o.writer->wait_for_matched(readers, left)) return false;
  }
  return true;
}

std::vector<std::string> Replayer::published_topics() const {
  std::vector<std::string> v;
  for (const auto& o : outs_) v.push_back(o.name);
  return v;
}

bool Replayer::wait_acknowledged(std::chrono::nanoseconds timeout) {
  bool ok = true;
  for (auto& o : outs_) ok = o.writer->wait_for_acknowledgments(timeout) && ok;
  return ok;
}

ReplayStats Replayer::run(ReplayControl& control, const std::function<void(std::uint64_t, const std::string&)>& on_message) {
  ReplayStats st;
  st.window_s = static_cast<double>(window_end_ - window_start_) * 1e-9;
  SessionReader::Range range;
  for (const auto& o : outs_) range.topic_ids.push_back(o.topic_id);
  range.from_ns = window_start_;
  range.to_ns = window_end_;
  if (options_.start_paused) control.pause();

  Prefetcher pre(session_, range, out_of_topic_, options_.prefetch, options_.loops);
  // Real-time scheduling of this (the publishing) thread, restored at the end.
  int old_policy = 0;
  sched_param old_param{};
  pthread_getschedparam(pthread_self(), &old_policy, &old_param);
  if (options_.realtime_priority > 0) {
    sched_param p{};
    p.sched_priority = std::min(options_.realtime_priority, 99);
    const int rc = pthread_setschedparam(pthread_self(), SCHED_FIFO, &p);
    st.realtime = rc == 0;
    if (rc != 0) spdlog::warn("replay: SCHED_FIFO {} refused ({}); normal scheduling", p.sched_priority, rc);
  }
  std::vector<std::int64_t> late, interval_err;
  const std::int64_t spin_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(options_.spin).count();
  const std::int64_t wall_start = now_ns();
  std::int64_t t0 = wall_start + 1'000'000;  // due time of window_start_
  bool pass_start = true;
  std::int64_t prev_pub = 0, prev_time = 0;
  bool have_prev = false;
  std::uint64_t index = 0;
  Item item;
  while (!control.stopped() && pre.pop(item)) {
    if (item.end_of_pass) {
      ++st.loops;
      pass_start = true;
      have_prev = false;
      index = 0;
      continue;
    }
    // Pause / step.
    bool stepped = false;
    if (control.paused()) {
      const std::int64_t paused_at = now_ns();
      while (control.paused() && !control.stopped()) {
        if (control.steps_.load() > 0) {
          control.steps_.fetch_sub(1);
          stepped = true;
          break;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
      }
      if (control.stopped()) break;
      if (!stepped) t0 += now_ns() - paused_at;  // resume: continue the schedule
      have_prev = false;
    }
    if (pass_start) {
      t0 = now_ns() + 1'000'000 - static_cast<std::int64_t>(static_cast<double>(item.time_ns - window_start_) /
                                                            options_.rate);
      pass_start = false;
    }
    const std::int64_t rel = static_cast<std::int64_t>(static_cast<double>(item.time_ns - window_start_) / options_.rate);
    std::int64_t due = t0 + rel;
    if (stepped) {
      due = now_ns();
      t0 = due - rel;  // a later resume continues from here
    }
    if (!options_.as_fast_as_possible && !stepped) {
      // Sleep in slices so a stop or pause is seen; busy-wait the last `spin`.
      for (;;) {
        const std::int64_t now = now_ns();
        if (due - now <= spin_ns || control.stopped() || control.paused()) break;
        sleep_until_ns(std::min(due - spin_ns, now + 50'000'000));
      }
      if (control.paused() || control.stopped()) {
        // Not published yet: handle the pause first, then publish this item.
        if (control.stopped()) break;
        const std::int64_t paused_at = now_ns();
        bool step_now = false;
        while (control.paused() && !control.stopped()) {
          if (control.steps_.load() > 0) {
            control.steps_.fetch_sub(1);
            step_now = true;
            break;
          }
          std::this_thread::sleep_for(std::chrono::milliseconds(2));
        }
        if (control.stopped()) break;
        if (step_now) {
          due = now_ns();
          t0 = due - rel;
        } else {
          t0 += now_ns() - paused_at;
          due = t0 + rel;
        }
        have_prev = false;
      }
      while (now_ns() < due) {
      }
    }
    const std::int64_t pub = now_ns();
    const bool ok = outs_[item.out].writer->write(item.data, item.source_ns);
    if (ok) {
      ++st.published;
    } else {
      ++st.failed;
    }
    if (!options_.as_fast_as_possible && !stepped) {
      late.push_back(pub - due);
      if (have_prev) {
        const double expected = static_cast<double>(item.time_ns - prev_time) / options_.rate;
        interval_err.push_back(static_cast<std::int64_t>(std::abs(static_cast<double>(pub - prev_pub) - expected)));
      }
      prev_pub = pub;
      prev_time = item.time_ns;
      have_prev = true;
    }
    if (on_message) on_message(index, outs_[item.out].name);
    ++index;
  }
  if (st.realtime) pthread_setschedparam(pthread_self(), old_policy, &old_param);
  st.wall_s = static_cast<double>(now_ns() - wall_start) * 1e-9;
  st.late_p50_ns = percentile(late, 0.50);
  st.late_p99_ns = percentile(late, 0.99);
  st.late_max_ns = late.empty() ? 0 : *std::max_element(late.begin(), late.end());
  st.interval_err_p50_ns = percentile(interval_err, 0.50);
  st.interval_err_p99_ns = percentile(interval_err, 0.99);
  st.interval_err_max_ns = interval_err.empty() ? 0 : *std::max_element(interval_err.begin(), interval_err.end());
  return st;
}

}  // namespace hil::recording
