#pragma once
/// @file types.h
/// Registers every rig type (hil_idl::*) with Fast DDS's process-wide
/// TypeObjectFactory, on the calling thread, before any participant exists.
///
/// Why: the fastddsgen -typeobject types announce their full TypeObject in
/// discovery, and Fast DDS 2.9.1 builds a DynamicType of every type it
/// discovers (PDP::check_and_notify_type_discovery). For a type it has not
/// registered itself whose TypeObject holds a sequence of a struct (Health:
/// sequence<TopicCount, 16>), that crashes with SIGSEGV in
/// TypeObjectFactory::get_sequence_identifier (seen in hil launch, which
/// never constructs a Health, and in Debian's fast-discovery-server, which
/// knows none of the rig's types). A type registers itself when its first
/// sample is constructed, so constructing one of each here is enough.

namespace hil::launch {

void register_types_now();

}  // namespace hil::launch
