// bench_dds: the baselines the rig's loop latency is measured against, on
// this machine, in the same run (`hil bench` runs this program beside the
// rig measurement).
//
//  BM_RawDdsRing/hops:N/<wakeup>  raw Fast DDS 2.9.1 (DDS API, no hil
//      layer): N processes in a ring, the origin publishes at 1 kHz and
//      waits for its sample to come back after N hops (the rig's loop is
//      plant -> ingest -> force -> valve -> plant: 4 hops). Payload: the
//      rig's SensorFrame (88 bytes of CDR); QoS as the rig's data topics:
//      RELIABLE, KEEP_LAST 8, VOLATILE; default transports (shared memory +
//      UDPv4), default participant QoS. <wakeup>: `waitset` (a thread blocks
//      on a WaitSet, as the rig's services do) or `listener`
//      (on_data_available forwards on the DDS receive thread).
//  BM_PipeRing/hops:N  the OS floor: the same ring over pipes.
//
// Each iteration is one round trip (manual time); counters p50_us, p99_us,
// max_us (of the round trips), timeouts (a sample not back within 100 ms),
// rate_hz. Extra flags (before Google Benchmark's own):
//   --hil_duration_s=S   seconds per benchmark (default 5; iterations = S x rate)
//   --hil_rate_hz=R      origin rate (default 1000)
//   --hil_domain=D       DDS domain (default 231)
//   --hil_fifo_priority=P  SCHED_FIFO priority of the ring's cyclic threads, as
//                        the rig's realtime.sched_fifo_priority (default 0: none)
//   --hil_dds_thread_priority=Q  SCHED_FIFO priority of every other thread of
//                        each ring member (Fast DDS's), as the rig's
//                        realtime.dds_thread_priority (default -1: P - 1; 0: normal)
//   --hil_best_effort    BEST_EFFORT instead of RELIABLE (the fastest the ring gets)
// Internal: --hil_forwarder=<i> --hil_hops=N --hil_wakeup=W (DDS ring member),
//           --hil_pipe_member (pipe ring member).
#include <benchmark/benchmark.h>
#include <fcntl.h>
#include <poll.h>
#include <pthread.h>
#include <sched.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <condition_variable>
#include <mutex>
#include <thread>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <fastdds/dds/core/condition/WaitSet.hpp>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <hil_idl/SensorFramePubSubTypes.h>

#include "hil/core/percentile.h"
#include "hil/rig/realtime.h"
#include "hil/transport/shm_sweep.h"

namespace {

namespace dds = eprosima::fastdds::dds;
using Clock = std::chrono::steady_clock;

double g_duration_s = 5.0;
double g_rate_hz = 1000.0;
int g_domain = 231;
int g_fifo_priority = 0;         // SCHED_FIFO for the ring's cyclic threads (0: normal scheduling)
int g_dds_thread_priority = -1;  // SCHED_FIFO for every other thread (-1: g_fifo_priority - 1)
bool g_best_effort = false;      // BEST_EFFORT instead of the rig's RELIABLE

/// The rig's real-time set-up, the same call its services make
/// (hil::rig::apply_realtime): SCHED_FIFO for the calling thread and every
/// other thread of the process (Fast DDS's). Call it once the ring member's
/// entities exist.
void enter_fifo() {
  hil::rig::RealtimeConfig c;
  c.sched_fifo_priority = g_fifo_priority;
  c.dds_thread_priority = g_dds_thread_priority;
  for (const auto& w : hil::rig::apply_realtime(c, -1).warnings) std::fprintf(stderr, "bench_dds: %s\n", w.c_str());
}

/// The calling thread back to normal scheduling (between benchmarks).
void leave_fifo() {
  sched_param normal{};
  pthread_setschedparam(pthread_self(), SCHED_OTHER, &normal);
}

std::atomic<bool> g_stop{false};

extern "C" void on_signal(int) { g_stop.store(true); }

std::int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch()).count();
}

void sleep_until_ns(std::int64_t t) {
  timespec ts{static_cast<time_t>(t / 1'000'000'000), static_cast<long>(t % 1'000'000'000)};
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

std::string topic_of(int hop) { return "bench/ring" + std::to_string(hop); }

// ---- one raw Fast DDS ring member -------------------------------------------

/// A participant with a reader of hop `in` and a writer of hop `out`.
class RingNode : public dds::DataReaderListener {
 public:
  RingNode(int in, int out, bool listener_mode) {
    auto* f = dds::DomainParticipantFactory::get_instance();
    dds::DomainParticipantQos pq = dds::PARTICIPANT_QOS_DEFAULT;
    pq.name("bench_ring" + std::to_string(in));
    participant_ = f->create_participant(static_cast<dds::DomainId_t>(g_domain), pq);
    if (participant_ == nullptr) throw std::runtime_error("create_participant failed");
    type_ = dds::TypeSupport(new hil_idl::SensorFramePubSubType());
    type_.register_type(participant_);
    in_topic_ = participant_->create_topic(topic_of(in), type_.get_type_name(), dds::TOPIC_QOS_DEFAULT);
    out_topic_ = in == out ? in_topic_ : participant_->create_topic(topic_of(out), type_.get_type_name(), dds::TOPIC_QOS_DEFAULT);
    pub_ = participant_->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
    sub_ = participant_->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
    dds::DataWriterQos wq = dds::DATAWRITER_QOS_DEFAULT;
    wq.reliability().kind = g_best_effort ? dds::BEST_EFFORT_RELIABILITY_QOS : dds::RELIABLE_RELIABILITY_QOS;
    wq.history().kind = dds::KEEP_LAST_HISTORY_QOS;
    wq.history().depth = 8;
    wq.durability().kind = dds::VOLATILE_DURABILITY_QOS;
    dds::DataReaderQos rq = dds::DATAREADER_QOS_DEFAULT;
    rq.reliability().kind = g_best_effort ? dds::BEST_EFFORT_RELIABILITY_QOS : dds::RELIABLE_RELIABILITY_QOS;
    rq.history().kind = dds::KEEP_LAST_HISTORY_QOS;
    rq.history().depth = 8;
    rq.durability().kind = dds::VOLATILE_DURABILITY_QOS;
    writer_ = pub_->create_datawriter(out_topic_, wq, nullptr);
    reader_ = sub_->create_datareader(in_topic_, rq, listener_mode ? this : nullptr,
                                      listener_mode ? dds::StatusMask::data_available() : dds::StatusMask::none());
    if (writer_ == nullptr || reader_ == nullptr || in_topic_ == nullptr || out_topic_ == nullptr) {
      throw std::runtime_error("creating the ring's entities failed");
    }
    condition_ = reader_->create_readcondition(dds::ANY_SAMPLE_STATE, dds::ANY_VIEW_STATE, dds::ANY_INSTANCE_STATE);
    waitset_.attach_condition(*condition_);
  }
  ~RingNode() override {
    waitset_.detach_condition(*condition_);
    reader_->delete_readcondition(condition_);
    participant_->delete_contained_entities();
    dds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }

  bool matched(int readers, int writers, std::chrono::seconds timeout) {
    const auto until = Clock::now() + timeout;
    while (Clock::now() < until && !g_stop.load()) {
      dds::PublicationMatchedStatus pm;
      dds::SubscriptionMatchedStatus sm;
      writer_->get_publication_matched_status(pm);
      reader_->get_subscription_matched_status(sm);
      if (pm.current_count >= readers && sm.current_count >= writers) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return false;
  }

  /// Forwarder: take and write on (waitset mode, this thread).
  void forward_loop() {
    dds::ConditionSeq active;
    while (!g_stop.load()) {
      if (waitset_.wait(active, eprosima::fastrtps::Duration_t(0, 100'000'000)) != ReturnCode_t::RETCODE_OK) continue;
      forward_all();
    }
  }

  void on_data_available(dds::DataReader*) override { forward_all(); }

  /// Origin: write seq k, wait until it comes back. @return round trip [ns], -1 on timeout
  std::int64_t round_trip(std::uint64_t k, bool listener_mode) {
    sample_.stamp().frame_seq(k);
    const std::int64_t t0 = now_ns();
    sample_.stamp().frame_stamp_ns(t0);
    writer_->write(&sample_);
    const std::int64_t deadline = t0 + 100'000'000;
    dds::ConditionSeq active;
    for (;;) {
      if (listener_mode) {
        std::unique_lock lock(mutex_);
        if (back_ == k + 1) return back_ns_ - t0;
      } else {
        dds::SampleInfo info;
        while (reader_->take_next_sample(&in_, &info) == ReturnCode_t::RETCODE_OK) {
          if (info.valid_data && in_.stamp().frame_seq() == k) return now_ns() - t0;
        }
      }
      const std::int64_t left = deadline - now_ns();
      if (left <= 0) return -1;
      if (listener_mode) {
        std::unique_lock lock(mutex_);
        cv_.wait_for(lock, std::chrono::nanoseconds(left), [&] { return back_ == k + 1; });
      } else {
        waitset_.wait(active, eprosima::fastrtps::Duration_t(0, static_cast<std::uint32_t>(std::min<std::int64_t>(left, 10'000'000))));
      }
    }
  }

  /// Origin in listener mode: the listener records the arrival.
  void set_origin() { origin_ = true; }

 private:
  void forward_all() {
    dds::SampleInfo info;
    while (reader_->take_next_sample(&in_, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      if (origin_) {
        {
          std::lock_guard lock(mutex_);
          back_ns_ = now_ns();
          back_ = in_.stamp().frame_seq() + 1;
        }
        cv_.notify_one();
      } else {
        writer_->write(&in_);
      }
    }
  }

  dds::DomainParticipant* participant_ = nullptr;
  dds::TypeSupport type_;
  dds::Topic* in_topic_ = nullptr;
  dds::Topic* out_topic_ = nullptr;
  dds::Publisher* pub_ = nullptr;
  dds::Subscriber* sub_ = nullptr;
  dds::DataWriter* writer_ = nullptr;
  dds::DataReader* reader_ = nullptr;
  dds::ReadCondition* condition_ = nullptr;
  dds::WaitSet waitset_;
  hil_idl::SensorFrame sample_;
  hil_idl::SensorFrame in_;
  bool origin_ = false;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::uint64_t back_ = 0;     // frame_seq + 1 of the last sample back (listener mode)
  std::int64_t back_ns_ = 0;   // when it arrived
};

// ---- children ------------------------------------------------------------------

std::string self_exe() { return std::filesystem::read_symlink("/proc/self/exe").string(); }

pid_t spawn(const std::vector<std::string>& args, int in_fd = -1, int out_fd = -1) {
  std::vector<std::string> a = args;
  std::vector<char*> argv;
  for (auto& s : a) argv.push_back(s.data());
  argv.push_back(nullptr);
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid == 0) {
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (getppid() != parent) _exit(126);
    if (in_fd >= 0) dup2(in_fd, STDIN_FILENO);
    if (out_fd >= 0) dup2(out_fd, STDOUT_FILENO);
    execv(argv[0], argv.data());
    _exit(127);
  }
  return pid;
}

/// SIGTERM, then SIGKILL for any that is still there after 5 s (Fast DDS's
/// teardown can hang on a loaded machine); what a killed child left in
/// /dev/shm is removed once every child is gone (the caller has deleted its
/// own participant by then).
void stop_children(const std::vector<pid_t>& pids) {
  hil::transport::ShmSweep shm(static_cast<std::uint32_t>(g_domain));
  for (pid_t p : pids) shm.note_process(p);
  for (pid_t p : pids) kill(p, SIGTERM);
  const auto until = Clock::now() + std::chrono::seconds(5);
  for (pid_t p : pids) {
    while (waitpid(p, nullptr, WNOHANG) == 0) {
      if (Clock::now() > until) {
        kill(p, SIGKILL);
        waitpid(p, nullptr, 0);
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }
  for (const auto& f : shm.sweep()) std::fprintf(stderr, "bench_dds: removed /dev/shm/%s (a killed child's)\n", f.c_str());
}

void report(benchmark::State& state, std::vector<std::int64_t>& rtt, std::uint64_t timeouts) {
  std::sort(rtt.begin(), rtt.end());
  auto q = [&](double p) { return static_cast<double>(hil::percentile_of_sorted(rtt, p)) * 1e-3; };
  state.counters["p50_us"] = q(0.50);
  state.counters["p90_us"] = q(0.90);
  state.counters["p99_us"] = q(0.99);
  state.counters["max_us"] = rtt.empty() ? 0.0 : static_cast<double>(rtt.back()) * 1e-3;
  state.counters["samples"] = static_cast<double>(rtt.size());
  // Round trips longer than one period: the rig counts these as deadline
  // misses, so here they are the floor of that count on this machine.
  const auto period_ns = static_cast<std::int64_t>(1e9 / g_rate_hz);
  state.counters["over_period"] =
      static_cast<double>(rtt.end() - std::upper_bound(rtt.begin(), rtt.end(), period_ns));
  state.counters["timeouts"] = static_cast<double>(timeouts);
  state.counters["rate_hz"] = g_rate_hz;
}

void BM_RawDdsRing(benchmark::State& state, int hops, bool listener_mode) {
  std::vector<pid_t> children;
  for (int i = 1; i < hops; ++i) {
    children.push_back(spawn({self_exe(), "--hil_forwarder=" + std::to_string(i), "--hil_hops=" + std::to_string(hops),
                              "--hil_wakeup=" + std::string(listener_mode ? "listener" : "waitset"),
                              "--hil_domain=" + std::to_string(g_domain),
                              "--hil_fifo_priority=" + std::to_string(g_fifo_priority),
                              "--hil_dds_thread_priority=" + std::to_string(g_dds_thread_priority),
                              "--hil_best_effort=" + std::string(g_best_effort ? "1" : "0")}));
  }
  std::vector<std::int64_t> rtt;
  std::uint64_t timeouts = 0;
  {
    auto node = std::make_unique<RingNode>(hops - 1, 0, listener_mode);
    RingNode& origin = *node;
    if (listener_mode) origin.set_origin();
    if (!origin.matched(1, 1, std::chrono::seconds(20))) {
      state.SkipWithError("the ring did not match within 20 s");
      node.reset();  // its participant gone before stop_children's sweep
      stop_children(children);
      return;
    }
    // Warm-up: until a sample comes back (every member matched both ways).
    std::uint64_t k = 1;
    for (int w = 0; w < 200 && origin.round_trip(k, listener_mode) < 0; ++w) ++k;
    for (int w = 0; w < 100; ++w) origin.round_trip(++k, listener_mode);
    const auto period_ns = static_cast<std::int64_t>(1e9 / g_rate_hz);
    rtt.reserve(static_cast<std::size_t>(state.max_iterations));
    enter_fifo();
    std::int64_t tick = now_ns() + period_ns;
    for (auto _ : state) {
      sleep_until_ns(tick);
      tick += period_ns;
      const std::int64_t d = origin.round_trip(++k, listener_mode);
      if (d < 0) {
        ++timeouts;
        state.SetIterationTime(0.1);
      } else {
        rtt.push_back(d);
        state.SetIterationTime(static_cast<double>(d) * 1e-9);
      }
      const std::int64_t now = now_ns();
      if (tick < now) tick = now + period_ns;  // fell behind: no burst to catch up
    }
    leave_fifo();
  }
  stop_children(children);
  report(state, rtt, timeouts);
}

int dds_forwarder(int index, int hops, bool listener_mode) {
  RingNode node(index - 1, index % hops, listener_mode);
  node.matched(1, 1, std::chrono::seconds(30));
  if (listener_mode) {
    enter_fifo();
    while (!g_stop.load()) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  } else {
    enter_fifo();
    node.forward_loop();
  }
  return 0;
}

// ---- the pipe ring -------------------------------------------------------------

int pipe_member() {
  enter_fifo();
  std::uint64_t v = 0;
  while (!g_stop.load()) {
    pollfd pf{STDIN_FILENO, POLLIN, 0};
    if (poll(&pf, 1, 100) != 1) continue;  // also wakes up for the stop flag
    const ssize_t n = read(STDIN_FILENO, &v, sizeof v);
    if (n != sizeof v) return 0;
    if (write(STDOUT_FILENO, &v, sizeof v) != sizeof v) return 0;
  }
  return 0;
}

void BM_PipeRing(benchmark::State& state, int hops) {
  // origin -> p[0] -> m1 -> p[1] -> m2 ... -> p[hops-1] -> origin
  std::vector<std::array<int, 2>> p(static_cast<std::size_t>(hops));
  for (auto& fd : p) {
    if (pipe(fd.data()) != 0) {
      state.SkipWithError("pipe failed");
      return;
    }
  }
  std::vector<pid_t> children;
  for (int i = 1; i < hops; ++i) {
    children.push_back(spawn({self_exe(), "--hil_pipe_member", "--hil_fifo_priority=" + std::to_string(g_fifo_priority)},
                             p[static_cast<std::size_t>(i - 1)][0],
                             p[static_cast<std::size_t>(i)][1]));
  }
  for (auto& fd : p) {
    fcntl(fd[0], F_SETFD, FD_CLOEXEC);
    fcntl(fd[1], F_SETFD, FD_CLOEXEC);
  }
  const int to_ring = p[0][1];
  const int from_ring = p[static_cast<std::size_t>(hops - 1)][0];
  std::vector<std::int64_t> rtt;
  rtt.reserve(static_cast<std::size_t>(state.max_iterations));
  const auto period_ns = static_cast<std::int64_t>(1e9 / g_rate_hz);
  std::uint64_t k = 0;
  std::uint64_t timeouts = 0;
  // One round trip: the value k back (older ones, after a timeout, skipped).
  auto round_trip = [&](int timeout_ms) {
    std::uint64_t v = k;
    if (write(to_ring, &v, sizeof v) != sizeof v) return false;
    for (;;) {
      pollfd pf{from_ring, POLLIN, 0};
      if (poll(&pf, 1, timeout_ms) != 1 || read(from_ring, &v, sizeof v) != sizeof v) return false;
      if (v == k) return true;
    }
  };
  // Warm-up: every member started (exec + start-up can take longer than a timeout).
  ++k;
  if (!round_trip(10000)) {
    state.SkipWithError("the pipe ring did not answer within 10 s");
    stop_children(children);
    return;
  }
  enter_fifo();
  std::int64_t tick = now_ns() + period_ns;
  for (auto _ : state) {
    sleep_until_ns(tick);
    tick += period_ns;
    ++k;
    const std::int64_t t0 = now_ns();
    const bool ok = round_trip(100);
    const std::int64_t d = now_ns() - t0;
    if (!ok) {
      ++timeouts;
      state.SetIterationTime(0.1);
    } else {
      rtt.push_back(d);
      state.SetIterationTime(static_cast<double>(d) * 1e-9);
    }
    const std::int64_t now = now_ns();
    if (tick < now) tick = now + period_ns;
  }
  leave_fifo();
  for (auto& fd : p) {
    close(fd[0]);
    close(fd[1]);
  }
  stop_children(children);
  report(state, rtt, timeouts);
}

bool take_flag(int& argc, char** argv, const std::string& name, std::string& value) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == name || a.rfind(name + "=", 0) == 0) {
      value = a.size() > name.size() ? a.substr(name.size() + 1) : "1";
      for (int j = i; j + 1 < argc; ++j) argv[j] = argv[j + 1];
      --argc;
      return true;
    }
  }
  return false;
}

}  // namespace

int main(int argc, char** argv) {
  struct sigaction sa{};
  sa.sa_handler = on_signal;
  sigaction(SIGTERM, &sa, nullptr);
  sigaction(SIGINT, &sa, nullptr);
  std::string v;
  if (take_flag(argc, argv, "--hil_domain", v)) g_domain = std::stoi(v);
  if (take_flag(argc, argv, "--hil_duration_s", v)) g_duration_s = std::stod(v);
  if (take_flag(argc, argv, "--hil_rate_hz", v)) g_rate_hz = std::stod(v);
  if (take_flag(argc, argv, "--hil_fifo_priority", v)) g_fifo_priority = std::stoi(v);
  if (take_flag(argc, argv, "--hil_dds_thread_priority", v)) g_dds_thread_priority = std::stoi(v);
  if (take_flag(argc, argv, "--hil_best_effort", v)) g_best_effort = v != "0";
  if (take_flag(argc, argv, "--hil_pipe_member", v)) return pipe_member();
  if (take_flag(argc, argv, "--hil_forwarder", v)) {
    const int index = std::stoi(v);
    std::string hops = "4";
    std::string wake = "waitset";
    take_flag(argc, argv, "--hil_hops", hops);
    take_flag(argc, argv, "--hil_wakeup", wake);
    try {
      return dds_forwarder(index, std::stoi(hops), wake == "listener");
    } catch (const std::exception& e) {
      std::fprintf(stderr, "bench_dds forwarder %d: %s\n", index, e.what());
      return 1;
    }
  }
  for (int a = 1; a < argc; ++a) {
    if (std::strcmp(argv[a], "--help") == 0 || std::strcmp(argv[a], "-h") == 0) {
      std::printf(
          "bench_dds: raw Fast DDS ring (the rig loop's hops) and pipe ring baselines, 1 kHz round trips\n"
          "  --hil_duration_s=S (default 5) --hil_rate_hz=R (default 1000) --hil_domain=D (default 231)\n"
          "  --hil_fifo_priority=P (SCHED_FIFO of the cyclic threads, default 0)\n"
          "  and Google Benchmark's flags (--benchmark_filter, --benchmark_format=json, --benchmark_out=F ...):\n\n");
      break;
    }
  }
  const auto iterations = static_cast<benchmark::IterationCount>(std::max(1.0, g_duration_s * g_rate_hz));
  for (const int hops : {4, 2}) {
    for (const bool listener : {false, true}) {
      const std::string name = "BM_RawDdsRing/hops:" + std::to_string(hops) + (listener ? "/listener" : "/waitset");
      benchmark::RegisterBenchmark(name.c_str(), [hops, listener](benchmark::State& s) { BM_RawDdsRing(s, hops, listener); })
          ->Iterations(iterations)
          ->UseManualTime()
          ->Unit(benchmark::kMicrosecond);
    }
    const std::string pname = "BM_PipeRing/hops:" + std::to_string(hops);
    benchmark::RegisterBenchmark(pname.c_str(), [hops](benchmark::State& s) { BM_PipeRing(s, hops); })
        ->Iterations(iterations)
        ->UseManualTime()
        ->Unit(benchmark::kMicrosecond);
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
