#include "hil/daq/protocol.h"

#include <bit>
#include <cstring>

namespace hil::daq {
namespace {

constexpr std::array<std::uint32_t, 256> make_crc_table() noexcept {
  std::array<std::uint32_t, 256> t{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1U) != 0 ? 0xEDB88320U ^ (c >> 1) : c >> 1;
    t[i] = c;
  }
  return t;
}
constexpr auto kCrcTable = make_crc_table();

// Little-endian field access at a byte offset (portable: shifts, no host order).
void put_u16(std::uint8_t* p, std::uint16_t v) noexcept {
  p[0] = static_cast<std::uint8_t>(v);
  p[1] = static_cast<std::uint8_t>(v >> 8);
}
void put_u32(std::uint8_t* p, std::uint32_t v) noexcept {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}
void put_u64(std::uint8_t* p, std::uint64_t v) noexcept {
  for (int i = 0; i < 8; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}
void put_f64(std::uint8_t* p, double v) noexcept { put_u64(p, std::bit_cast<std::uint64_t>(v)); }

std::uint16_t get_u16(const std::uint8_t* p) noexcept {
  return static_cast<std::uint16_t>(p[0] | (p[1] << 8));
}
std::uint32_t get_u32(const std::uint8_t* p) noexcept {
  std::uint32_t v = 0;
  for (int i = 3; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}
std::uint64_t get_u64(const std::uint8_t* p) noexcept {
  std::uint64_t v = 0;
  for (int i = 7; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}
double get_f64(const std::uint8_t* p) noexcept { return std::bit_cast<double>(get_u64(p)); }

void put_header(const Header& h, Datagram& out) noexcept {
  std::uint8_t* p = out.data();
  put_u32(p + 0, kMagic);
  put_u16(p + 4, kVersion);
  put_u16(p + 6, static_cast<std::uint16_t>(h.type));
  put_u64(p + 8, h.frame_seq);
  put_u64(p + 16, static_cast<std::uint64_t>(h.stamp_ns));
  put_f64(p + 24, h.t_s);
}

std::size_t finish(Datagram& out, std::size_t size) noexcept {
  const std::uint32_t c = crc32(std::span<const std::uint8_t>(out.data(), size - kCrcSize));
  put_u32(out.data() + size - kCrcSize, c);
  return size;
}

}  // namespace

const char* to_string(MessageType t) noexcept {
  switch (t) {
    case MessageType::sensor_frame: return "sensor_frame";
    case MessageType::valve_command: return "valve_command";
    case MessageType::plant_truth: return "plant_truth";
    case MessageType::control: return "control";
    case MessageType::status: return "status";
  }
  return "unknown";
}

const char* to_string(DaqState s) noexcept {
  switch (s) {
    case DaqState::ready: return "ready";
    case DaqState::running: return "running";
    case DaqState::safe_state: return "safe_state";
    case DaqState::finished: return "finished";
    case DaqState::stopped: return "stopped";
  }
  return "unknown";
}

const char* to_string(DecodeError e) noexcept {
  switch (e) {
    case DecodeError::none: return "ok";
    case DecodeError::too_short: return "shorter than a header";
    case DecodeError::bad_magic: return "bad magic";
    case DecodeError::bad_version: return "unsupported version";
    case DecodeError::bad_type: return "unknown message type";
    case DecodeError::bad_size: return "size does not match the message type";
    case DecodeError::bad_crc: return "CRC mismatch";
  }
  return "?";
}

std::size_t datagram_size(MessageType t) noexcept {
  switch (t) {
    case MessageType::sensor_frame: return kSensorFrameSize;
    case MessageType::valve_command: return kValveCommandSize;
    case MessageType::plant_truth: return kPlantTruthSize;
    case MessageType::control: return kControlSize;
    case MessageType::status: return kStatusSize;
  }
  return 0;
}

std::uint32_t crc32(std::span<const std::uint8_t> bytes) noexcept {
  std::uint32_t c = 0xFFFFFFFFU;
  for (const std::uint8_t b : bytes) c = kCrcTable[(c ^ b) & 0xFFU] ^ (c >> 8);
  return c ^ 0xFFFFFFFFU;
}

std::size_t encode_sensor_frame(const SensorFrame& f, Datagram& out) noexcept {
  put_header({MessageType::sensor_frame, f.stamp.frame_seq, f.stamp.frame_stamp_ns, f.t_s}, out);
  for (std::size_t i = 0; i < kSensorChannelCount; ++i) put_f64(out.data() + kHeaderSize + 8 * i, f.raw[i]);
  return finish(out, kSensorFrameSize);
}

std::size_t encode_valve_command(const FrameStamp& answers, double t_s, const ValveCommandBody& body,
                                 Datagram& out) noexcept {
  put_header({MessageType::valve_command, answers.frame_seq, answers.frame_stamp_ns, t_s}, out);
  put_f64(out.data() + kHeaderSize, body.i_sv_m);
  put_f64(out.data() + kHeaderSize + 8, body.bypass_cmd);
  return finish(out, kValveCommandSize);
}

std::size_t encode_plant_truth(const PlantTruth& x, const RoadSample& r, Datagram& out) noexcept {
  put_header({MessageType::plant_truth, x.stamp.frame_seq, x.stamp.frame_stamp_ns, x.t_s}, out);
  const double v[17] = {x.z_r_m,       x.dz_r_mps,        x.z_s_m,  x.dz_s_mps, x.ddz_s_mps2,      x.z_u_m,
                        x.dz_u_mps,    x.ddz_u_mps2,      x.f_a_n,  x.x_sp_m,   x.x_v_m,           x.i_sv_applied_m,
                        x.tyre_load_n, x.bypass_opening,  r.t_s,    r.z_r_m,    r.dz_r_mps};
  for (std::size_t i = 0; i < 17; ++i) put_f64(out.data() + kHeaderSize + 8 * i, v[i]);
  put_u64(out.data() + kHeaderSize + 8 * 17, x.faults_active);
  return finish(out, kPlantTruthSize);
}

std::size_t encode_control(ControlOp op, Datagram& out) noexcept {
  put_header({MessageType::control, 0, 0, 0.0}, out);
  put_u32(out.data() + kHeaderSize, static_cast<std::uint32_t>(op));
  put_u32(out.data() + kHeaderSize + 4, 0);
  return finish(out, kControlSize);
}

std::size_t encode_status(const StatusBody& s, Datagram& out) noexcept {
  put_header({MessageType::status, s.steps, 0, 0.0}, out);
  std::uint8_t* p = out.data() + kHeaderSize;
  put_u32(p + 0, static_cast<std::uint32_t>(s.state));
  put_u32(p + 4, s.mode);
  put_u64(p + 8, s.steps);
  put_u64(p + 16, s.step_count);
  put_u64(p + 24, s.missed_commands);
  put_u64(p + 32, s.safe_entries);
  return finish(out, kStatusSize);
}

DecodeError decode_header(std::span<const std::uint8_t> b, Header& out) noexcept {
  if (b.size() < kHeaderSize + kCrcSize) return DecodeError::too_short;
  if (get_u32(b.data()) != kMagic) return DecodeError::bad_magic;
  if (get_u16(b.data() + 4) != kVersion) return DecodeError::bad_version;
  const auto type = static_cast<MessageType>(get_u16(b.data() + 6));
  const std::size_t size = datagram_size(type);
  if (size == 0) return DecodeError::bad_type;
  if (b.size() != size) return DecodeError::bad_size;
  if (crc32(b.first(size - kCrcSize)) != get_u32(b.data() + size - kCrcSize)) return DecodeError::bad_crc;
  out.type = type;
  out.frame_seq = get_u64(b.data() + 8);
  out.stamp_ns = static_cast<std::int64_t>(get_u64(b.data() + 16));
  out.t_s = get_f64(b.data() + 24);
  return DecodeError::none;
}

void decode_sensor_frame(std::span<const std::uint8_t> b, const Header& h, SensorFrame& out) noexcept {
  out.stamp = {h.frame_seq, h.stamp_ns};
  out.t_s = h.t_s;
  for (std::size_t i = 0; i < kSensorChannelCount; ++i) out.raw[i] = get_f64(b.data() + kHeaderSize + 8 * i);
}

ValveCommandBody decode_valve_command(std::span<const std::uint8_t> b) noexcept {
  return {get_f64(b.data() + kHeaderSize), get_f64(b.data() + kHeaderSize + 8)};
}

void decode_plant_truth(std::span<const std::uint8_t> b, const Header& h, PlantTruth& x, RoadSample& r) noexcept {
  const std::uint8_t* p = b.data() + kHeaderSize;
  x.stamp = {h.frame_seq, h.stamp_ns};
  x.t_s = h.t_s;
  r.stamp = x.stamp;
  double* const fields[17] = {&x.z_r_m,       &x.dz_r_mps,       &x.z_s_m, &x.dz_s_mps, &x.ddz_s_mps2, &x.z_u_m,
                              &x.dz_u_mps,    &x.ddz_u_mps2,     &x.f_a_n, &x.x_sp_m,   &x.x_v_m,      &x.i_sv_applied_m,
                              &x.tyre_load_n, &x.bypass_opening, &r.t_s,   &r.z_r_m,    &r.dz_r_mps};
  for (std::size_t i = 0; i < 17; ++i) *fields[i] = get_f64(p + 8 * i);
  x.faults_active = get_u64(p + 8 * 17);
}

ControlOp decode_control(std::span<const std::uint8_t> b) noexcept {
  return static_cast<ControlOp>(get_u32(b.data() + kHeaderSize));
}

StatusBody decode_status(std::span<const std::uint8_t> b) noexcept {
  const std::uint8_t* p = b.data() + kHeaderSize;
  StatusBody s;
  s.state = static_cast<DaqState>(get_u32(p + 0));
  s.mode = get_u32(p + 4);
  s.steps = get_u64(p + 8);
  s.step_count = get_u64(p + 16);
  s.missed_commands = get_u64(p + 24);
  s.safe_entries = get_u64(p + 32);
  return s;
}

}  // namespace hil::daq
