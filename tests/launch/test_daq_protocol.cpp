// The DAQ link's protocol (deploy/daq-protocol.md): sizes, the CRC-32 check
// value, bit-exact round trips, and rejection of every kind of bad datagram.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <limits>

#include "hil/daq/protocol.h"
#include "hil/daq/udp.h"

namespace hil::daq {
namespace {

std::span<const std::uint8_t> view(const Datagram& d, std::size_t n) { return {d.data(), n}; }

TEST(DaqProtocol, SizesAndCrcCheckValue) {
  EXPECT_EQ(kSensorFrameSize, 100U);
  EXPECT_EQ(kValveCommandSize, 52U);
  EXPECT_EQ(kPlantTruthSize, 180U);
  EXPECT_EQ(kControlSize, 44U);
  EXPECT_EQ(kStatusSize, 76U);
  const char* text = "123456789";
  EXPECT_EQ(crc32({reinterpret_cast<const std::uint8_t*>(text), 9}), 0xCBF43926U);
}

TEST(DaqProtocol, SensorFrameRoundTripsBitForBitLittleEndian) {
  SensorFrame f;
  f.stamp = {123456789012ULL, -42};
  f.t_s = 0.1 + 0.2;
  const double nan_payload = std::bit_cast<double>(0x7FF8000000000123ULL);
  f.raw = {1e-300, -0.0, std::numeric_limits<double>::infinity(), nan_payload, 4.9e-324, -1.5, 3.0, 1e300};
  Datagram d{};
  const std::size_t n = encode_sensor_frame(f, d);
  ASSERT_EQ(n, kSensorFrameSize);
  // Little-endian on the wire: magic bytes "HDAQ", version 3, type 1.
  EXPECT_EQ(std::memcmp(d.data(), "HDAQ", 4), 0);
  EXPECT_EQ(d[4], 3);
  EXPECT_EQ(d[5], 0);
  EXPECT_EQ(d[6], 1);
  EXPECT_EQ(d[8], static_cast<std::uint8_t>(123456789012ULL & 0xFF));
  Header h;
  ASSERT_EQ(decode_header(view(d, n), h), DecodeError::none);
  EXPECT_EQ(h.type, MessageType::sensor_frame);
  SensorFrame g;
  decode_sensor_frame(view(d, n), h, g);
  EXPECT_EQ(g.stamp.frame_seq, f.stamp.frame_seq);
  EXPECT_EQ(g.stamp.frame_stamp_ns, f.stamp.frame_stamp_ns);
  EXPECT_EQ(std::bit_cast<std::uint64_t>(g.t_s), std::bit_cast<std::uint64_t>(f.t_s));
  for (std::size_t i = 0; i < kSensorChannelCount; ++i) {
    EXPECT_EQ(std::bit_cast<std::uint64_t>(g.raw[i]), std::bit_cast<std::uint64_t>(f.raw[i])) << i;
  }
}

TEST(DaqProtocol, TruthCommandControlStatusRoundTrip) {
  PlantTruth x;
  x.stamp = {7, 7000000};
  x.t_s = 0.007;
  x.z_r_m = 0.01;
  x.tyre_load_n = -123.5;
  x.i_sv_applied_m = 2e-4;
  x.bypass_opening = 0.375;
  x.faults_active = 0x8000'0000'0000'0005ULL;  // items 0, 2 and 63
  RoadSample r;
  r.t_s = 0.007;
  r.z_r_m = 0.011;
  r.dz_r_mps = -0.5;
  Datagram d{};
  std::size_t n = encode_plant_truth(x, r, d);
  Header h;
  ASSERT_EQ(decode_header(view(d, n), h), DecodeError::none);
  PlantTruth y;
  RoadSample s;
  decode_plant_truth(view(d, n), h, y, s);
  EXPECT_EQ(y.stamp.frame_seq, 7U);
  EXPECT_EQ(y.z_r_m, x.z_r_m);
  EXPECT_EQ(y.tyre_load_n, x.tyre_load_n);
  EXPECT_EQ(y.i_sv_applied_m, x.i_sv_applied_m);
  EXPECT_EQ(y.bypass_opening, 0.375);
  EXPECT_EQ(y.faults_active, x.faults_active);
  EXPECT_EQ(s.t_s, r.t_s);
  EXPECT_EQ(s.stamp.frame_seq, 7U);
  EXPECT_EQ(s.z_r_m, r.z_r_m);
  EXPECT_EQ(s.dz_r_mps, r.dz_r_mps);

  n = encode_valve_command({9, 9000000}, 0.009, {-1.25e-4, 0.625}, d);
  ASSERT_EQ(decode_header(view(d, n), h), DecodeError::none);
  EXPECT_EQ(h.type, MessageType::valve_command);
  EXPECT_EQ(h.frame_seq, 9U);
  EXPECT_EQ(decode_valve_command(view(d, n)).i_sv_m, -1.25e-4);
  EXPECT_EQ(decode_valve_command(view(d, n)).bypass_cmd, 0.625);
  // The bypass command's bytes on the wire: the second f64 of the body, little-endian.
  EXPECT_EQ(d[kHeaderSize + 8 + 7], 0x3F);  // 0.625 = 0x3FE4000000000000
  EXPECT_EQ(d[kHeaderSize + 8 + 6], 0xE4);

  n = encode_control(ControlOp::stop, d);
  ASSERT_EQ(decode_header(view(d, n), h), DecodeError::none);
  EXPECT_EQ(decode_control(view(d, n)), ControlOp::stop);

  StatusBody st{DaqState::safe_state, 1, 10, 7000, 12, 1};
  n = encode_status(st, d);
  ASSERT_EQ(decode_header(view(d, n), h), DecodeError::none);
  const StatusBody st2 = decode_status(view(d, n));
  EXPECT_EQ(st2.state, DaqState::safe_state);
  EXPECT_EQ(st2.mode, 1U);
  EXPECT_EQ(st2.steps, 10U);
  EXPECT_EQ(st2.step_count, 7000U);
  EXPECT_EQ(st2.missed_commands, 12U);
  EXPECT_EQ(st2.safe_entries, 1U);
}

TEST(DaqProtocol, RejectsBadDatagrams) {
  Datagram d{};
  const std::size_t n = encode_valve_command({1, 2}, 0.0, {1.0, 0.0}, d);
  Header h;
  EXPECT_EQ(decode_header(view(d, 10), h), DecodeError::too_short);
  EXPECT_EQ(decode_header(view(d, n - 1), h), DecodeError::bad_size);
  Datagram e = d;
  e[0] ^= 1;
  EXPECT_EQ(decode_header(view(e, n), h), DecodeError::bad_magic);
  e = d;
  e[4] = 1;  // version 1 (no bypass field): rejected, never misread
  EXPECT_EQ(decode_header(view(e, n), h), DecodeError::bad_version);
  e[4] = 2;  // version 2 (no fault mask): likewise
  EXPECT_EQ(decode_header(view(e, n), h), DecodeError::bad_version);
  e = d;
  e[6] = 99;
  EXPECT_EQ(decode_header(view(e, n), h), DecodeError::bad_type);
  e = d;
  e[kHeaderSize] ^= 0x10;  // one bit of i_sv
  EXPECT_EQ(decode_header(view(e, n), h), DecodeError::bad_crc);
}

TEST(DaqProtocol, UdpAddressesAreChecked) {
  EXPECT_NO_THROW(UdpAddress::parse("127.0.0.1:6600", "--listen"));
  EXPECT_THROW(UdpAddress::parse("127.0.0.1", "--listen"), std::invalid_argument);
  EXPECT_THROW(UdpAddress::parse("localhost:6600", "--listen"), std::invalid_argument);
  EXPECT_THROW(UdpAddress::parse("127.0.0.1:70000", "--listen"), std::invalid_argument);
  try {
    UdpAddress::parse("1.2.3:x", "--daq");
    ADD_FAILURE();
  } catch (const std::invalid_argument& ex) {
    EXPECT_NE(std::string(ex.what()).find("--daq"), std::string::npos);
  }
}

TEST(DaqProtocol, DatagramsCrossLoopback) {
  UdpSocket a(UdpAddress::parse("127.0.0.1:6690", "a"), UdpAddress::parse("127.0.0.1:6691", "b"));
  UdpSocket b(UdpAddress::parse("127.0.0.1:6691", "b"), UdpAddress::parse("127.0.0.1:6690", "a"));
  Datagram d{};
  const std::size_t n = encode_control(ControlOp::start, d);
  ASSERT_TRUE(a.send(view(d, n)));
  Datagram in{};
  const auto got = b.receive(in, std::chrono::seconds(2));
  ASSERT_EQ(got, static_cast<std::ptrdiff_t>(n));
  Header h;
  ASSERT_EQ(decode_header(view(in, n), h), DecodeError::none);
  EXPECT_EQ(decode_control(view(in, n)), ControlOp::start);
  EXPECT_EQ(b.receive(in, std::chrono::milliseconds(10)), 0);  // nothing more: a timeout

  // A third socket on the host is not b's peer: its datagram is dropped
  // before decoding (a forged command on the link), and counted.
  UdpSocket c(UdpAddress::parse("127.0.0.1:6692", "c"), UdpAddress::parse("127.0.0.1:6691", "b"));
  ASSERT_TRUE(c.send(view(d, n)));
  std::ptrdiff_t r = 0;
  for (int i = 0; i < 200 && r == 0; ++i) r = b.receive(in, std::chrono::milliseconds(10));
  EXPECT_EQ(r, -3);
  EXPECT_EQ(b.foreign_datagrams(), 1U);
  ASSERT_TRUE(a.send(view(d, n)));  // the peer still gets through
  EXPECT_EQ(b.receive(in, std::chrono::seconds(2)), static_cast<std::ptrdiff_t>(n));
}

}  // namespace
}  // namespace hil::daq
