// Every topic type through DDS, one process, two participants (intraprocess
// delivery off): values bit-identical, FrameStamp intact, the source
// timestamp given to write_w_timestamp arrives.

#include <gtest/gtest.h>

#include <chrono>
#include <iostream>
#include <string>
#include <type_traits>

#include "hil/transport/convert.h"
#include "samples.h"
#include "test_util.h"

namespace hil::transport::test {
namespace {

class RoundTrip : public DdsTest {
 protected:
  template <class T>
  void send_and_compare(Participant& pub, Participant& sub, const std::string& topic, const T& sample,
                        std::int64_t source_ns) {
    SCOPED_TRACE(topic);
    QosConfig q;  // reliable, keep_last 1
    q.history = History::keep_all;
    Reader<T> reader(sub, topic, q);
    Writer<T> writer(pub, topic, q);
    ASSERT_TRUE(writer.wait_for_matched(1, kMatchTimeout));
    ASSERT_TRUE(reader.wait_for_matched(1, kMatchTimeout));
    note_shm();

    ASSERT_TRUE(writer.write(sample, source_ns));
    T got;
    SampleMeta meta;
    ASSERT_TRUE(reader.wait_take(got, meta, kDataTimeout));

    EXPECT_EQ(cdr_bytes(got), cdr_bytes(sample)) << "not bit-identical";
    if constexpr (std::is_same_v<T, hil_idl::FrameStamp>) {
      EXPECT_EQ(got, sample);
    } else {
      EXPECT_EQ(got.stamp().frame_seq(), sample.stamp().frame_seq());
      EXPECT_EQ(got.stamp().frame_stamp_ns(), sample.stamp().frame_stamp_ns());
    }
    // DDS carries time as seconds + 2^-32 s fractions: exact to 1 ns.
    EXPECT_NEAR(static_cast<double>(meta.source_timestamp_ns), static_cast<double>(source_ns), 1.0);
    EXPECT_GT(meta.reception_timestamp_ns, 0);
    EXPECT_EQ(meta.sequence_number, 1U);
    EXPECT_EQ(writer.counters().samples_written, 1U);
    EXPECT_EQ(reader.counters().samples_taken, 1U);
    EXPECT_FALSE(reader.take(got)) << "exactly one sample";
    max_error_ns_ = std::max(max_error_ns_, std::abs(meta.source_timestamp_ns - source_ns));
  }

  std::int64_t max_error_ns_ = 0;
};

TEST_F(RoundTrip, EveryTypeBitIdentical) {
  SampleMaker m(2026);
  // Dates that exercise the fraction conversion: 2026-12-12 plus odd ns.
  const std::int64_t t0 = 1'796'947'200'123'456'789LL;
  {
    Participant pub(loopback(101, "rt_pub"));
    Participant sub(loopback(101, "rt_sub"));
    send_and_compare(pub, sub, "hil/sensor_frame", to_idl(m.sensor_frame()), t0 + 1);
    send_and_compare(pub, sub, "hil/plant_state", to_idl(m.plant_state()), t0 + 2);
    send_and_compare(pub, sub, "hil/plant_truth", to_idl(m.plant_truth()), t0 + 3);
    send_and_compare(pub, sub, "hil/road_sample", to_idl(m.road_sample()), t0 + 4);
    send_and_compare(pub, sub, "hil/force_demand", to_idl(m.force_demand()), t0 + 5);
    send_and_compare(pub, sub, "hil/valve_command", to_idl(m.valve_command()), t0 + 6);
    send_and_compare(pub, sub, "hil/gains", to_idl(m.gains()), t0 + 7);
    send_and_compare(pub, sub, "hil/rig_command", m.rig_command(), t0 + 8);
    send_and_compare(pub, sub, "hil/rig_status", m.rig_status(), t0 + 9);
    send_and_compare(pub, sub, "hil/health", m.health(), t0 + 999'999'999);
    // Timestamp zero and one below a whole second.
    send_and_compare(pub, sub, "hil/frame_stamp_a", to_idl(m.stamp()), 0);
    send_and_compare(pub, sub, "hil/frame_stamp_b", to_idl(m.stamp()), 999'999'999);

    // And back to the signal structs: identical.
    const hil::PlantState ps = m.plant_state();
    Reader<hil_idl::PlantState> r(sub, "hil/plant_state_2");
    Writer<hil_idl::PlantState> w(pub, "hil/plant_state_2");
    ASSERT_TRUE(w.wait_for_matched(1, kMatchTimeout));
    ASSERT_TRUE(r.wait_for_matched(1, kMatchTimeout));
    ASSERT_TRUE(w.write(to_idl(ps)));
    hil_idl::PlantState got;
    SampleMeta meta;
    ASSERT_TRUE(r.wait_take(got, meta, kDataTimeout));
    expect_identical(ps, from_idl(got));
    EXPECT_GT(meta.source_timestamp_ns, 0) << "write() stamps with the writer's clock";
  }
  std::cout << "[measured] max |source_timestamp - write_w_timestamp| = " << max_error_ns_ << " ns\n";
}

}  // namespace
}  // namespace hil::transport::test
