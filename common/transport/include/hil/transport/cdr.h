#pragma once
/// @file cdr.h
/// A sample's CDR bytes, with its fastddsgen PubSubType (a Fast DDS
/// TopicDataType): a 4-byte encapsulation header, then the CDR stream,
/// identical to what Fast DDS puts on the wire. What a session file stores
/// and a replay publishes.

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace eprosima::fastdds::dds {
class TopicDataType;
}

namespace hil::transport {

/// Decodes `cdr` into `sample` (of `type`'s type). Never throws; the
/// bytes stay the caller's. @return false if they do not decode
bool decode_cdr(eprosima::fastdds::dds::TopicDataType& type, std::span<const std::uint8_t> cdr,
                void* sample) noexcept;

/// Encodes samples into one buffer of the type's largest size, allocated
/// once (the recorder's hot path). Padding is zeroed.
class CdrEncoder {
 public:
  explicit CdrEncoder(std::size_t max_size) : buffer_(max_size) {}
  /// The bytes of `sample`, valid until the next call; empty if the type refuses it.
  std::span<const std::uint8_t> encode(eprosima::fastdds::dds::TopicDataType& type, const void* sample) noexcept;

 private:
  std::vector<std::uint8_t> buffer_;  // zeroed up to the last sample's length before each encoding
  std::size_t last_length_ = 0;
};

}  // namespace hil::transport
