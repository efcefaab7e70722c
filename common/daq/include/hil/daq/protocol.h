#pragma once
/// @file protocol.h
/// The binary UDP protocol of the rig's data-acquisition unit (DAQ), as
/// specified in deploy/daq-protocol.md: little-endian, one fixed-size
/// datagram per message, a 32-byte header, a body per message type and a
/// CRC-32 trailer.
///
///     offset size  field
///          0    4  magic      0x51414448 ("HDAQ" on the wire)
///          4    2  version    3 (2 had no fault mask in PLANT_TRUTH, 1 no bypass: rejected as bad_version)
///          6    2  type       MessageType
///          8    8  frame_seq  u64: the sensor frame the message belongs to / answers
///         16    8  stamp_ns   i64: that frame's stamp
///         24    8  t_s        f64: scenario time of that frame
///         32    …  body       per type (below)
///        end-4  4  crc32      CRC-32 (IEEE 802.3, as zlib's crc32) of every byte before it
///
/// Encoding and decoding are real-time safe: fixed-size stack buffers, no
/// allocation, no exception, no logging. Doubles travel as their IEEE-754
/// bit patterns, so a value arrives bit for bit (NaN payloads included).

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "hil/core/signals.h"

namespace hil::daq {

inline constexpr std::uint32_t kMagic = 0x51414448U;  // bytes 48 44 41 51 = "HDAQ"
inline constexpr std::uint16_t kVersion = 3;
inline constexpr std::size_t kHeaderSize = 32;
inline constexpr std::size_t kCrcSize = 4;

enum class MessageType : std::uint16_t {
  sensor_frame = 1,   ///< DAQ -> host: the 8 raw channels of frame k
  valve_command = 2,  ///< host -> DAQ: i_sv and the bypass command answering frame k
  plant_truth = 3,    ///< DAQ -> host, simulated plants only: ground truth and road at frame k
  control = 4,        ///< host -> DAQ: start / stop
  status = 5,         ///< DAQ -> host: state and counters (periodic and on change)
};
const char* to_string(MessageType t) noexcept;

/// Datagram size of each type (header + body + CRC).
inline constexpr std::size_t kSensorFrameSize = kHeaderSize + 8 * 8 + kCrcSize;   // 100
inline constexpr std::size_t kValveCommandSize = kHeaderSize + 2 * 8 + kCrcSize;  // 52
inline constexpr std::size_t kPlantTruthSize = kHeaderSize + 18 * 8 + kCrcSize;   // 180
inline constexpr std::size_t kControlSize = kHeaderSize + 8 + kCrcSize;           // 44
inline constexpr std::size_t kStatusSize = kHeaderSize + 40 + kCrcSize;           // 76
inline constexpr std::size_t kMaxDatagramSize = kPlantTruthSize;
std::size_t datagram_size(MessageType t) noexcept;  ///< 0 for an unknown type

enum class ControlOp : std::uint32_t {
  start = 1,  ///< the host is ready (every rig process matched): begin stepping
  stop = 2,   ///< stop stepping and exit (also the acknowledgement of `finished`)
};

enum class DaqState : std::uint32_t {
  ready = 1,       ///< waiting for start (sent every 100 ms until it arrives)
  running = 2,
  safe_state = 3,  ///< missed commands: valve at the safe current, then passive
  finished = 4,    ///< the scenario's last step is done (sent until stop arrives)
  stopped = 5,     ///< stopped by the host or a signal before the end
};
const char* to_string(DaqState s) noexcept;

struct Header {
  MessageType type = MessageType::sensor_frame;
  std::uint64_t frame_seq = 0;
  std::int64_t stamp_ns = 0;
  double t_s = 0.0;
};

struct StatusBody {
  DaqState state = DaqState::ready;
  std::uint32_t mode = 0;           ///< 0 lockstep, 1 real-time
  std::uint64_t steps = 0;          ///< steps advanced
  std::uint64_t step_count = 0;     ///< steps of the scenario
  std::uint64_t missed_commands = 0;
  std::uint64_t safe_entries = 0;   ///< times the safe state was entered
};

using Datagram = std::array<std::uint8_t, kMaxDatagramSize>;

/// VALVE_COMMAND's body.
struct ValveCommandBody {
  double i_sv_m = 0.0;      ///< spool command [m]
  double bypass_cmd = 0.0;  ///< bypass opening commanded, 0 closed .. 1 open (control/bypass_blend.h)
};

/// CRC-32 (reflected polynomial 0xEDB88320, init and final xor 0xFFFFFFFF).
std::uint32_t crc32(std::span<const std::uint8_t> bytes) noexcept;

// ---- encoding: each returns the datagram size written into `out` ----------
std::size_t encode_sensor_frame(const SensorFrame& f, Datagram& out) noexcept;
std::size_t encode_valve_command(const FrameStamp& answers, double t_s, const ValveCommandBody& body,
                                 Datagram& out) noexcept;
std::size_t encode_plant_truth(const PlantTruth& truth, const RoadSample& road, Datagram& out) noexcept;
std::size_t encode_control(ControlOp op, Datagram& out) noexcept;
std::size_t encode_status(const StatusBody& s, Datagram& out) noexcept;

// ---- decoding --------------------------------------------------------------
enum class DecodeError : std::uint8_t { none, too_short, bad_magic, bad_version, bad_type, bad_size, bad_crc };
const char* to_string(DecodeError e) noexcept;

/// Checks size, magic, version, type and CRC, and reads the header.
DecodeError decode_header(std::span<const std::uint8_t> bytes, Header& out) noexcept;

// Bodies of a datagram decode_header() accepted (with the matching type).
void decode_sensor_frame(std::span<const std::uint8_t> bytes, const Header& h, SensorFrame& out) noexcept;
ValveCommandBody decode_valve_command(std::span<const std::uint8_t> bytes) noexcept;
void decode_plant_truth(std::span<const std::uint8_t> bytes, const Header& h, PlantTruth& truth,
                        RoadSample& road) noexcept;
ControlOp decode_control(std::span<const std::uint8_t> bytes) noexcept;
StatusBody decode_status(std::span<const std::uint8_t> bytes) noexcept;

}  // namespace hil::daq
