#include "bondline/bus/bus_reader.hpp"

#include <array>
#include <utility>

#include "bondline/bus/bus_error.hpp"
#include "topic_traits.hpp"

namespace bondline::bus {
namespace {

// Samples per dds_take, and batches per call: a call takes at most 2048
// samples, so a flooding writer cannot keep the caller in takeSamples().
constexpr int kBatchSize = 64;
constexpr int kMaxBatchesPerCall = 32;

InstanceState instanceStateOf(dds_instance_state_t state) {
  switch (state) {
    case DDS_IST_ALIVE: return InstanceState::alive;
    case DDS_IST_NOT_ALIVE_DISPOSED: return InstanceState::disposed;
    case DDS_IST_NOT_ALIVE_NO_WRITERS: return InstanceState::no_writers;
  }
  return InstanceState::no_writers;
}

}  // namespace

const char* instanceStateName(InstanceState state) {
  switch (state) {
    case InstanceState::alive: return "alive";
    case InstanceState::no_writers: return "no_writers";
    case InstanceState::disposed: return "disposed";
  }
  return "unknown";
}

template <typename Message>
struct BusReader<Message>::Implementation {
  using Wire = typename detail::TopicTraits<Message>::Wire;

  std::shared_ptr<detail::EntityNode> participant;
  std::shared_ptr<detail::EntityNode> topic;
  std::shared_ptr<detail::EntityNode> reader;
  std::shared_ptr<detail::EntityNode> read_condition;  // created with the waitset, on first wait
  std::shared_ptr<detail::EntityNode> waitset;
  std::string vehicle_filter;
  std::uint64_t rejected = 0;
  std::array<Wire, kBatchSize> samples{};
  std::array<void*, kBatchSize> sample_pointers{};
  std::array<dds_sample_info_t, kBatchSize> infos{};
};

template <typename Message>
BusReader<Message>::BusReader(const BusParticipant& participant, const ReaderOptions& options)
    : implementation_(std::make_unique<Implementation>()) {
  using Traits = detail::TopicTraits<Message>;
  const std::shared_ptr<detail::EntityNode>& participant_node = participant.node();
  if (!participant_node) throw BusError("BusReader", 0, "the participant was moved from");
  Implementation& self = *implementation_;
  self.participant = participant_node;
  self.vehicle_filter = options.vehicle_id;
  self.topic = std::make_shared<detail::EntityNode>(detail::createTopic<Message>(participant_node->entity),
                                                    participant_node);
  const detail::QosPointer qos = detail::readerQos(Traits::kKind);
  self.reader = std::make_shared<detail::EntityNode>(
      detail::checkEntity(dds_create_reader(participant_node->entity, self.topic->entity, qos.get(), nullptr),
                          "dds_create_reader", Traits::kName),
      self.topic);
  for (int index = 0; index < kBatchSize; ++index) self.sample_pointers[index] = &self.samples[index];
}

template <typename Message>
BusReader<Message>::~BusReader() = default;
template <typename Message>
BusReader<Message>::BusReader(BusReader&&) noexcept = default;
template <typename Message>
BusReader<Message>& BusReader<Message>::operator=(BusReader&&) noexcept = default;

template <typename Message>
std::vector<ReceivedSample<Message>> BusReader<Message>::takeSamples() {
  using Wire = typename Implementation::Wire;
  Implementation& self = *implementation_;
  std::vector<ReceivedSample<Message>> received;
  for (int batch = 0; batch < kMaxBatchesPerCall; ++batch) {
    // A sample that carries only an instance state has just its key written
    // by Cyclone; clearing the key first means a stale id can never show.
    for (Wire& sample : self.samples) sample.vehicle_id[0] = '\0';
    const dds_return_t count =
        dds_take(self.reader->entity, self.sample_pointers.data(), self.infos.data(), kBatchSize, kBatchSize);
    detail::checkReturn(count, "dds_take", topicName());
    for (int index = 0; index < count; ++index) {
      const dds_sample_info_t& info = self.infos[index];
      std::string vehicle_id = detail::vehicleIdOf(self.samples[index]);
      if (vehicle_id.empty()) {  // no writer of ours sends one: the key is what makes a sample mean anything
        ++self.rejected;
        continue;
      }
      if (!self.vehicle_filter.empty() && vehicle_id != self.vehicle_filter) continue;
      ReceivedSample<Message> sample;
      sample.instance_state = instanceStateOf(info.instance_state);
      if (info.valid_data) {
        sample.message = detail::fromWire(self.samples[index]);
        if (!sample.message) {
          ++self.rejected;
          continue;
        }
      }
      sample.vehicle_id = std::move(vehicle_id);
      received.push_back(std::move(sample));
    }
    if (count < kBatchSize) break;
  }
  return received;
}

template <typename Message>
std::vector<Message> BusReader<Message>::takeAll() {
  std::vector<Message> messages;
  for (ReceivedSample<Message>& sample : takeSamples()) {
    if (sample.message) messages.push_back(std::move(*sample.message));
  }
  return messages;
}

template <typename Message>
bool BusReader<Message>::waitForData(std::chrono::nanoseconds timeout) {
  Implementation& self = *implementation_;
  if (!self.waitset) {
    self.read_condition = std::make_shared<detail::EntityNode>(
        detail::checkEntity(dds_create_readcondition(self.reader->entity, DDS_ANY_STATE), "dds_create_readcondition",
                            topicName()),
        self.reader);
    self.waitset = std::make_shared<detail::EntityNode>(
        detail::checkEntity(dds_create_waitset(self.participant->entity), "dds_create_waitset", topicName()),
        self.participant);
    detail::checkReturn(dds_waitset_attach(self.waitset->entity, self.read_condition->entity, 0),
                        "dds_waitset_attach", topicName());
  }
  const dds_return_t triggered = dds_waitset_wait(self.waitset->entity, nullptr, 0, timeout.count());
  detail::checkReturn(triggered, "dds_waitset_wait", topicName());
  return triggered > 0;
}

template <typename Message>
int BusReader<Message>::matchedWriterCount() const {
  dds_subscription_matched_status_t status{};
  detail::checkReturn(dds_get_subscription_matched_status(implementation_->reader->entity, &status),
                      "dds_get_subscription_matched_status", topicName());
  return static_cast<int>(status.current_count);
}

template <typename Message>
int BusReader<Message>::aliveWriterCount() const {
  dds_liveliness_changed_status_t status{};
  detail::checkReturn(dds_get_liveliness_changed_status(implementation_->reader->entity, &status),
                      "dds_get_liveliness_changed_status", topicName());
  return static_cast<int>(status.alive_count);
}

template <typename Message>
std::uint64_t BusReader<Message>::rejectedSampleCount() const {
  return implementation_->rejected;
}

template <typename Message>
const char* BusReader<Message>::topicName() const {
  return detail::TopicTraits<Message>::kName;
}

template class BusReader<SkillGoal>;
template class BusReader<SkillStatus>;
template class BusReader<VehicleStateMessage>;
template class BusReader<DetectionMessage>;
template class BusReader<SensorTruthMessage>;

}  // namespace bondline::bus
