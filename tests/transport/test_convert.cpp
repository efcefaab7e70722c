// Conversions hil:: <-> hil_idl:: are exact, both directions: every bit of
// every double (NaN payloads, signalling NaNs, -0, infinities, denormals),
// every integer and flag.

#include <gtest/gtest.h>

#include "hil/transport/convert.h"
#include "samples.h"
#include "test_util.h"

namespace hil::transport::test {
namespace {

constexpr int kIterations = 2000;

template <class Signal, class Make>
void round_trip_many(Make make) {
  SampleMaker m(0xC0FFEE);
  for (int i = 0; i < kIterations; ++i) {
    const Signal in = make(m);
    IdlOf<Signal> idl;
    to_idl(in, idl);
    Signal out;
    from_idl(idl, out);
    expect_identical(in, out);
    // And the value forms give the same.
    expect_identical(in, from_idl(to_idl(in)));
    // IDL -> signal -> IDL is exact too (same CDR bytes).
    EXPECT_EQ(cdr_bytes(idl), cdr_bytes(to_idl(out)));
    if (::testing::Test::HasFailure()) {
      ADD_FAILURE() << "first failing iteration " << i;
      return;
    }
  }
}

TEST(Convert, SensorFrameExact) { round_trip_many<hil::SensorFrame>([](SampleMaker& m) { return m.sensor_frame(); }); }
TEST(Convert, PlantStateExact) { round_trip_many<hil::PlantState>([](SampleMaker& m) { return m.plant_state(); }); }
TEST(Convert, PlantTruthExact) { round_trip_many<hil::PlantTruth>([](SampleMaker& m) { return m.plant_truth(); }); }
TEST(Convert, RoadSampleExact) { round_trip_many<hil::RoadSample>([](SampleMaker& m) { return m.road_sample(); }); }
TEST(Convert, ForceDemandExact) { round_trip_many<hil::ForceDemand>([](SampleMaker& m) { return m.force_demand(); }); }
TEST(Convert, ValveCommandExact) { round_trip_many<hil::ValveCommand>([](SampleMaker& m) { return m.valve_command(); }); }
TEST(Convert, GainsExact) { round_trip_many<hil::Gains>([](SampleMaker& m) { return m.gains(); }); }

TEST(Convert, FrameStampExtremes) {
  for (const hil::FrameStamp in : {hil::FrameStamp{0, 0}, hil::FrameStamp{~0ULL, INT64_MIN},
                                   hil::FrameStamp{1, INT64_MAX}, hil::FrameStamp{1ULL << 63, -1}}) {
    hil_idl::FrameStamp idl;
    to_idl(in, idl);
    EXPECT_EQ(idl.frame_seq(), in.frame_seq);
    EXPECT_EQ(idl.frame_stamp_ns(), in.frame_stamp_ns);
    expect_identical(in, from_idl(idl));
  }
}

TEST(Convert, ChannelOrderIsSensorChannel) {
  hil::SensorFrame f;
  for (std::size_t i = 0; i < f.raw.size(); ++i) f.raw[i] = static_cast<double>(i) + 0.5;
  const auto idl = to_idl(f);
  EXPECT_EQ(idl.raw()[static_cast<std::size_t>(hil::SensorChannel::body_disp)], 0.5);
  EXPECT_EQ(idl.raw()[static_cast<std::size_t>(hil::SensorChannel::spool_pos)], 7.5);
}

TEST(Convert, DefaultsMatch) {
  // A default hil::Gains (the paper's gains) survives unchanged.
  const hil::Gains g;
  expect_identical(g, from_idl(to_idl(g)));
  const hil::PlantState s;
  EXPECT_TRUE(from_idl(to_idl(s)).valid);
}

}  // namespace
}  // namespace hil::transport::test
