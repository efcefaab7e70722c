// hil-ingest: raw sensor frames -> calibrated, validated plant state
// (hil::ingest::Ingest, the object `hil sim` runs). Every frame of
// hil/sensor_frame, in order, gives one hil/plant_state with the frame's
// stamp; a rejected frame (non-finite or out-of-range channel, stale
// sequence) is published valid = false with the last good values held, and
// its reason is logged (at most once per status period).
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
        state_w_(rt.writer<Topic::plant_state>()) {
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
    const hil::PlantState state = ingest_.process(frame_);
    tr::to_idl(state, state_idl_);
    state_w_.write(state_idl_);
    auto& st = rt_.stats();
    ++st.cycles;
    st.last = state.stamp;
    if (!state.valid) reject_.note(hil::rig::InputFault::invalid, state.stamp.frame_seq, state.reject_mask);
    const auto& c = ingest_.counters();
    st.rejected_inputs = c.rejected_frames;
    st.stale_inputs = c.stale;
    st.compute.record(hil::rig::monotonic_ns() - t0);
  }

  void report() {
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
};

}  // namespace

int main(int argc, char** argv) {
  ServiceRuntime rt(hil::rig::Role::ingest,
                    "hil-ingest: raw sensor frames -> calibrated, validated plant state (rejects non-finite and "
                    "out-of-range samples with a logged reason)");
  return rt.main(argc, argv, [](ServiceRuntime& r) { return IngestService(r).run(); });
}
