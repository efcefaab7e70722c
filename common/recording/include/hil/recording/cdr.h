#pragma once
/// @file cdr.h
/// Typed CDR encoding and decoding of rig samples with their fastddsgen
/// PubSubType (hil/transport/cdr.h does the bytes): what a session stores,
/// identical to what Fast DDS puts on the wire.

#include <cstdint>
#include <span>
#include <vector>

#include "hil/transport/cdr.h"
#include "hil/transport/types.h"

namespace hil::recording {

/// Decodes `cdr` into `out` with `type` (reuse one PubSubType on hot paths:
/// constructing one allocates). @return false if the bytes do not decode
template <class T, class PubSubT>
bool decode_cdr(PubSubT& type, std::span<const std::uint8_t> cdr, T& out) noexcept {
  return transport::decode_cdr(type, cdr, &out);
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
  transport::CdrEncoder encoder(type.m_typeSize);
  const auto bytes = encoder.encode(type, &sample);
  return {bytes.begin(), bytes.end()};
}

}  // namespace hil::recording
