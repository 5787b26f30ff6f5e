#include "bondline/bus/bus_writer.hpp"

#include <cmath>
#include <set>
#include <string>
#include <utility>

#include "topic_traits.hpp"

namespace bondline::bus {

template <typename Message>
struct BusWriter<Message>::Implementation {
  using Wire = typename detail::TopicTraits<Message>::Wire;

  ~Implementation() {
    // A clean exit: dispose every instance written, so readers tell it from a
    // writer that died (whose instances end NOT_ALIVE_NO_WRITERS instead).
    for (const std::string& vehicle_id : written_vehicle_ids) {
      Wire key{};
      vehicle_id.copy(key.vehicle_id, sizeof(key.vehicle_id) - 1);
      (void)dds_dispose(writer->entity, &key);
    }
    // A reliable writer deleted at once (the process exiting) may take its
    // disposes with it: let the readers acknowledge them first, for a bounded
    // time (a best-effort writer returns at once).
    if (!written_vehicle_ids.empty()) (void)dds_wait_for_acks(writer->entity, kDisposeAckTimeout);
  }

  static constexpr dds_duration_t kDisposeAckTimeout = DDS_MSECS(300);

  std::shared_ptr<detail::EntityNode> topic;
  std::shared_ptr<detail::EntityNode> writer;
  std::set<std::string> written_vehicle_ids;
};

template <typename Message>
BusWriter<Message>::BusWriter(const BusParticipant& participant, const WriterOptions& options)
    : implementation_(std::make_unique<Implementation>()) {
  using Traits = detail::TopicTraits<Message>;
  if (!std::isfinite(options.liveliness_lease_s) || options.liveliness_lease_s <= 0.0) {
    throw BusError("BusWriter", 0,
                   std::string(Traits::kName) + ": liveliness lease must be finite and > 0 s, got " +
                       std::to_string(options.liveliness_lease_s));
  }
  const std::shared_ptr<detail::EntityNode>& participant_node = participant.node();
  if (!participant_node) throw BusError("BusWriter", 0, "the participant was moved from");
  implementation_->topic = std::make_shared<detail::EntityNode>(
      detail::createTopic<Message>(participant_node->entity), participant_node);
  const detail::QosPointer qos = detail::writerQos(Traits::kKind, options.liveliness_lease_s);
  implementation_->writer = std::make_shared<detail::EntityNode>(
      detail::checkEntity(dds_create_writer(participant_node->entity, implementation_->topic->entity, qos.get(),
                                            nullptr),
                          "dds_create_writer", Traits::kName),
      implementation_->topic);
}

template <typename Message>
BusWriter<Message>::~BusWriter() = default;
template <typename Message>
BusWriter<Message>::BusWriter(BusWriter&&) noexcept = default;
template <typename Message>
BusWriter<Message>& BusWriter<Message>::operator=(BusWriter&&) noexcept = default;

template <typename Message>
Status<BusCode> BusWriter<Message>::publish(const Message& message) {
  using Traits = detail::TopicTraits<Message>;
  if (!implementation_) return failure(BusCode::dds_error, "the writer was moved from");
  typename Traits::Wire wire{};
  if (const auto problem = detail::toWire(message, wire)) {
    return failure(BusCode::invalid_message,
                   std::string(Traits::kName) + " for '" + message.vehicle_id + "' not sent: " + *problem);
  }
  const dds_return_t result = dds_write(implementation_->writer->entity, &wire);
  if (result < 0) {
    return failure(BusCode::dds_error, std::string("dds_write on ") + Traits::kName + " failed with " +
                                           dds_strretcode(result) + " (" + std::to_string(result) + ")");
  }
  implementation_->written_vehicle_ids.insert(message.vehicle_id);
  return {};
}

template <typename Message>
int BusWriter<Message>::matchedReaderCount() const {
  dds_publication_matched_status_t status{};
  detail::checkReturn(dds_get_publication_matched_status(implementation_->writer->entity, &status),
                      "dds_get_publication_matched_status", topicName());
  return static_cast<int>(status.current_count);
}

template <typename Message>
const char* BusWriter<Message>::topicName() const {
  return detail::TopicTraits<Message>::kName;
}

template class BusWriter<SkillGoal>;
template class BusWriter<SkillStatus>;
template class BusWriter<VehicleStateMessage>;
template class BusWriter<DetectionMessage>;
template class BusWriter<SensorTruthMessage>;

}  // namespace bondline::bus
