#include "hil/transport/cdr.h"

#include <cstring>

#include <fastdds/dds/topic/TopicDataType.hpp>
#include <fastdds/rtps/common/SerializedPayload.h>

namespace hil::transport {

namespace {

/// A SerializedPayload_t over bytes it does not own (its destructor frees
/// `data` unless it is null again).
struct BorrowedPayload {
  eprosima::fastrtps::rtps::SerializedPayload_t payload;
  BorrowedPayload(std::uint8_t* data, std::size_t size) {
    payload.data = data;
    payload.length = static_cast<std::uint32_t>(size);
    payload.max_size = static_cast<std::uint32_t>(size);
  }
  ~BorrowedPayload() {
    payload.data = nullptr;
    payload.length = 0;
    payload.max_size = 0;
  }
  BorrowedPayload(const BorrowedPayload&) = delete;
  BorrowedPayload& operator=(const BorrowedPayload&) = delete;
};

}  // namespace

bool decode_cdr(eprosima::fastdds::dds::TopicDataType& type, std::span<const std::uint8_t> cdr,
                void* sample) noexcept {
  if (cdr.size() < 4 || cdr.size() > 0xFFFFFFFFu) return false;
  BorrowedPayload p(const_cast<std::uint8_t*>(cdr.data()), cdr.size());
  try {
    return type.deserialize(&p.payload, sample);
  } catch (...) {
    return false;
  }
}

std::span<const std::uint8_t> CdrEncoder::encode(eprosima::fastdds::dds::TopicDataType& type,
                                                 const void* sample) noexcept {
  // Zero what the previous sample wrote, so alignment padding (which Fast
  // CDR skips without writing) is deterministic.
  std::memset(buffer_.data(), 0, last_length_);
  BorrowedPayload p(buffer_.data(), buffer_.size());
  p.payload.length = 0;
  bool ok = false;
  try {
    ok = type.serialize(const_cast<void*>(sample), &p.payload);
  } catch (...) {
    ok = false;
  }
  last_length_ = ok ? p.payload.length : buffer_.size();
  if (!ok) return {};
  return {buffer_.data(), p.payload.length};
}

}  // namespace hil::transport
