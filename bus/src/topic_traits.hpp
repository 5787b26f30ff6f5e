#pragma once
// Private: which wire type, topic name and QoS profile belong to each message.
#include "message_conversion.hpp"
#include "qos_profiles.hpp"

namespace bondline::bus::detail {

template <typename Message>
struct TopicTraits;

template <>
struct TopicTraits<SkillGoal> {
  using Wire = bondline_bus_SkillGoal;
  static constexpr const char* kName = "bondline_skill_goal";
  static constexpr TopicKind kKind = TopicKind::skill_goal;
  static const dds_topic_descriptor_t* descriptor() { return &bondline_bus_SkillGoal_desc; }
};

template <>
struct TopicTraits<SkillStatus> {
  using Wire = bondline_bus_SkillStatus;
  static constexpr const char* kName = "bondline_skill_status";
  static constexpr TopicKind kKind = TopicKind::skill_status;
  static const dds_topic_descriptor_t* descriptor() { return &bondline_bus_SkillStatus_desc; }
};

template <>
struct TopicTraits<VehicleStateMessage> {
  using Wire = bondline_bus_VehicleState;
  static constexpr const char* kName = "bondline_vehicle_state";
  static constexpr TopicKind kKind = TopicKind::vehicle_state;
  static const dds_topic_descriptor_t* descriptor() { return &bondline_bus_VehicleState_desc; }
};

template <>
struct TopicTraits<DetectionMessage> {
  using Wire = bondline_bus_Detection;
  static constexpr const char* kName = "bondline_detection";
  static constexpr TopicKind kKind = TopicKind::detection;
  static const dds_topic_descriptor_t* descriptor() { return &bondline_bus_Detection_desc; }
};

template <>
struct TopicTraits<SensorTruthMessage> {
  using Wire = bondline_bus_SensorTruth;
  static constexpr const char* kName = "bondline_sensor_truth";
  static constexpr TopicKind kKind = TopicKind::sensor_truth;
  static const dds_topic_descriptor_t* descriptor() { return &bondline_bus_SensorTruth_desc; }
};

// Creates (or finds) the topic of `Message` in `participant`.
template <typename Message>
dds_entity_t createTopic(dds_entity_t participant) {
  using Traits = TopicTraits<Message>;
  const QosPointer qos = topicQos(Traits::kKind);
  return checkEntity(dds_create_topic(participant, Traits::descriptor(), Traits::kName, qos.get(), nullptr),
                     "dds_create_topic", Traits::kName);
}

}  // namespace bondline::bus::detail
