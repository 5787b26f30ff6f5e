#pragma once
// Private: the QoS of every bus topic, defined once (qos_profiles.cpp).
#include "dds_call.hpp"

namespace bondline::bus::detail {

enum class TopicKind { skill_goal, skill_status, vehicle_state, detection, sensor_truth };

QosPointer topicQos(TopicKind kind);
QosPointer writerQos(TopicKind kind, double liveliness_lease_s);
QosPointer readerQos(TopicKind kind);

}  // namespace bondline::bus::detail
