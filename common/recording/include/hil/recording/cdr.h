#pragma once
/// @file cdr.h
/// Typed CDR encoding and decoding of rig samples with their fastddsgen
/// PubSubType: the bytes a session stores (4-byte encapsulation header, then
/// the CDR stream), identical to what Fast DDS puts on the wire.

#include <cstdint>
#include <cstring>
#include <span>
#include <vector>

#include <fastdds/rtps/common/SerializedPayload.h>

#include "hil/transport/types.h"

namespace hil::recording {

/// Decodes `cdr` into `out` with `type` (reuse one PubSubType on hot paths:
/// constructing one allocates). @return false if the bytes do not decode
template <class T, class PubSubT>
bool decode_cdr(PubSubT& type, std::span<const std::uint8_t> cdr, T& out) noexcept {
  if (cdr.size() < 4 || cdr.size() > 0xFFFFFFFFu) return false;
  eprosima::fastrtps::rtps::SerializedPayload_t payload;
  payload.data = const_cast<eprosima::fastrtps::rtps::octet*>(cdr.data());
  payload.length = static_cast<std::uint32_t>(cdr.size());
  payload.max_size = payload.length;
  bool ok = false;
  try {
    ok = type.deserialize(&payload, &out);
  } catch (...) {
    ok = false;
  }
  payload.data = nullptr;  // not ours: the destructor must not free it
  payload.length = 0;
  payload.max_size = 0;
  return ok;
}

/// Decodes `cdr` into `out`. @return false if the bytes do not decode
template <class T, class PubSubT = typename transport::TopicTraits<T>::PubSubType>
bool decode_cdr(std::span<const std::uint8_t> cdr, T& out) noexcept {
  PubSubT type;
  return decode_cdr(type, cdr, out);
}

/// Encodes `sample` (padding zeroed). Empty if the type refuses it.
template <class T, class PubSubT = typename transport::TopicTraits<T>::PubSubType>
std::vector<std::uint8_t> encode_cdr(const T& sample) {
  PubSubT type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.m_typeSize);
  std::memset(payload.data, 0, payload.max_size);
  bool ok = false;
  try {
    ok = type.serialize(const_cast<T*>(&sample), &payload);
  } catch (...) {
    ok = false;
  }
  if (!ok) return {};
  return {payload.data, payload.data + payload.length};
}

}  // namespace hil::recording
