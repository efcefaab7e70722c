// hil-ingest: raw sensor frames -> calibrated, validated plant state
// (hil::ingest::Ingest, the object `hil sim` runs). Every frame of
// hil/sensor_frame, in order, gives one hil/plant_state with the frame's
// stamp; a rejected frame (non-finite or out-of-range channel, stale
// sequence) is published valid = false with the last good values held, and
// its reason is logged (at most once per status period). A frame beyond
// timing.frame_window of the newest one (hil::rig::FrameWindow) is rejected
// before ingest sees it: counted, logged, not published, and the genuine
// frames after it are not stale.
#include <spdlog/spdlog.h>

#include "hil/ingest/ingest.h"
#include "hil/rig/rig.h"
#include "hil/transport/convert.h"

namespace {

using hil::rig::ServiceRuntime;
using hil::rig::Topic;
namespace tr = hil::transport;

class IngestService {
 public:
  explicit IngestService(ServiceRuntime& rt)
      : rt_(rt),
        ingest_(rt.scenario().ingest),
        frame_r_(rt.reader<Topic::sensor_frame>()),
        state_w_(rt.writer<Topic::plant_state>()),
        window_(static_cast<std::uint64_t>(rt.rig().timing.frame_window)) {
    ingest_.reset();
    waiter_.add(frame_r_);
    rt_.watch_commands(waiter_);
    rt_.on_report([this] { report(); });
  }

  int run() {
    rt_.announce_ready();
    rt_.enter_realtime();
    while (rt_.running()) {
      if (waiter_.wait(std::chrono::milliseconds(100))) {
        while (frame_r_.take(frame_idl_)) step();
      }
      rt_.housekeeping();
    }
    return 0;
  }

 private:
  void step() noexcept {
    const std::int64_t t0 = hil::rig::monotonic_ns();
    tr::from_idl(frame_idl_, frame_);
    auto& st = rt_.stats();
    using hil::rig::InputFault;
    if (!window_.admit(frame_.stamp.frame_seq)) {
      future_.note(InputFault::future_frame, frame_.stamp.frame_seq);
      st.last_rejection = InputFault::future_frame;
    } else {
      const hil::ingest::IngestCounters before = ingest_.counters();
      const hil::PlantState state = ingest_.process(frame_);
      tr::to_idl(state, state_idl_);
      state_w_.write(state_idl_);
      ++st.cycles;
      st.last = state.stamp;
      const auto& c = ingest_.counters();
      if (!state.valid) reject_.note(InputFault::invalid, state.stamp.frame_seq, state.reject_mask);
      if (c.out_of_range > before.out_of_range) st.last_rejection = InputFault::out_of_range;
      if (c.non_finite > before.non_finite) st.last_rejection = InputFault::non_finite;
      if (state.valid) {
        const auto finding = hil::ingest::main_finding(ingest_.last_flags());
        if (finding != hil::ingest::PlausibilityCheck::none) {
          st.last_detection = finding;
          st.detected_by_check = ingest_.plausibility_counters().frames_by_check();
        }
      }
    }
    // Ingest's own counters per reason (a frame may have both), and the frames beyond the window.
    const auto& c = ingest_.counters();
    st.rejected_inputs = c.rejected_frames + future_.count;
    st.rejected_by_fault[static_cast<std::size_t>(InputFault::non_finite)] = c.non_finite;
    st.rejected_by_fault[static_cast<std::size_t>(InputFault::out_of_range)] = c.out_of_range;
    st.rejected_by_fault[static_cast<std::size_t>(InputFault::future_frame)] = future_.count;
    st.stale_inputs = c.stale;
    st.compute.record(hil::rig::monotonic_ns() - t0);
  }

  void report() {
    hil::rig::warn_new_rejections(future_, "nothing published for it");
    const auto& found = ingest_.plausibility_counters();
    if (const std::string news = hil::ingest::describe_new_findings(found, reported_findings_); !news.empty()) {
      spdlog::warn("plausibility checks (ingest.checks) since the last report: {}; last frame {}", news,
                   state_idl_.stamp().frame_seq());
    }
    reported_findings_ = found;
    const std::uint64_t n = reject_.take_unreported();
    if (n == 0) return;
    const auto& c = ingest_.counters();
    spdlog::warn("rejected {} sensor frame(s) since the last report ({} of {} in total: {} non-finite, {} out of "
                 "range, {} stale); last: frame {}: {}",
                 n, c.rejected_frames, c.frames, c.non_finite, c.out_of_range, c.stale, reject_.last_seq,
                 hil::ingest::Ingest::describe_rejection(reject_.last_mask));
  }

  ServiceRuntime& rt_;
  hil::ingest::Ingest ingest_;
  tr::Reader<hil_idl::SensorFrame>& frame_r_;
  tr::Writer<hil_idl::PlantState>& state_w_;
  tr::Waiter waiter_;
  hil_idl::SensorFrame frame_idl_;
  hil_idl::PlantState state_idl_;
  hil::SensorFrame frame_;
  hil::rig::RejectLog reject_{"sensor_frame"};
  hil::rig::FrameWindow window_;
  hil::rig::RejectLog future_{"sensor_frame"};
  hil::ingest::PlausibilityCounters reported_findings_{};
};

}  // namespace

int main(int argc, char** argv) {
  ServiceRuntime rt(hil::rig::Role::ingest,
                    "hil-ingest: raw sensor frames -> calibrated, validated plant state (rejects non-finite and "
                    "out-of-range samples with a logged reason)");
  return rt.main(argc, argv, [](ServiceRuntime& r) { return IngestService(r).run(); });
}
