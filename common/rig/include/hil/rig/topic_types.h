#pragma once
/// @file topic_types.h
/// The IDL type of each rig topic, at compile time: a service asks for
/// `writer<Topic::plant_state>()` and gets a Writer<hil_idl::PlantState>,
/// so a topic can never be published with the wrong type.

#include "hil/rig/topics.h"
#include "hil/transport/types.h"

namespace hil::rig {

template <Topic t>
struct TopicTypeOf;

#define HIL_RIG_TOPIC_TYPE(topic, Type)   \
  template <>                             \
  struct TopicTypeOf<Topic::topic> {      \
    using type = hil_idl::Type;           \
  };
HIL_RIG_TOPIC_TYPE(sensor_frame, SensorFrame)
HIL_RIG_TOPIC_TYPE(plant_truth, PlantTruth)
HIL_RIG_TOPIC_TYPE(road_sample, RoadSample)
HIL_RIG_TOPIC_TYPE(plant_state, PlantState)
HIL_RIG_TOPIC_TYPE(force_demand, ForceDemand)
HIL_RIG_TOPIC_TYPE(valve_command, ValveCommand)
HIL_RIG_TOPIC_TYPE(gains, Gains)
HIL_RIG_TOPIC_TYPE(rig_command, RigCommand)
HIL_RIG_TOPIC_TYPE(rig_status, RigStatus)
HIL_RIG_TOPIC_TYPE(health, Health)
#undef HIL_RIG_TOPIC_TYPE

template <Topic t>
using IdlType = typename TopicTypeOf<t>::type;

// The transport's default topic names must be the rig's (one source of truth
// for the names is topics.h; this keeps the two from drifting apart).
static_assert(transport::TopicTraits<hil_idl::PlantState>::default_topic == topic_name(Topic::plant_state));
static_assert(transport::TopicTraits<hil_idl::SensorFrame>::default_topic == topic_name(Topic::sensor_frame));
static_assert(transport::TopicTraits<hil_idl::ValveCommand>::default_topic == topic_name(Topic::valve_command));
static_assert(transport::TopicTraits<hil_idl::Health>::default_topic == topic_name(Topic::health));

}  // namespace hil::rig
