#pragma once
// Typed readers for the four mission messages; poll-style, no callbacks: DDS's
// own threads fill the reader's history in the background and never call into
// user code. takeAll() empties it.
//
// A reader may be restricted to one vehicle id (an agent reading its goals):
// samples of other vehicles are taken and dropped.
#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "bondline/bus/bus_participant.hpp"
#include "bondline/core/mission_messages.hpp"
#include "bondline/core/truth_messages.hpp"

namespace bondline::bus {

struct ReaderOptions {
  std::string vehicle_id;  // empty: every vehicle
};

// What DDS knows about the writers of one vehicle's instance.
enum class InstanceState : std::uint8_t {
  alive = 0,   // at least one writer is alive
  no_writers,  // every writer lost its liveliness (its lease expired: it died or hangs)
  disposed,    // the writer disposed the instance (a clean exit deletes the writer)
};

const char* instanceStateName(InstanceState state);

template <typename Message>
struct ReceivedSample {
  std::string vehicle_id;
  std::optional<Message> message;  // empty when the sample only reports a state change
  InstanceState instance_state = InstanceState::alive;
};

template <typename Message>
class BusReader {
 public:
  // Throws BusError when a DDS call fails.
  explicit BusReader(const BusParticipant& participant, const ReaderOptions& options = {});
  ~BusReader();
  BusReader(BusReader&&) noexcept;
  BusReader& operator=(BusReader&&) noexcept;
  BusReader(const BusReader&) = delete;
  BusReader& operator=(const BusReader&) = delete;

  // Every message received since the last take, in arrival order per vehicle.
  // Samples that fail validation (an empty vehicle id, non-finite numbers,
  // unknown enums) are dropped and counted. Throws BusError when DDS fails.
  std::vector<Message> takeAll();

  // The same, with the instance state of each vehicle, including samples that
  // carry no message but report that a vehicle's writers are gone.
  std::vector<ReceivedSample<Message>> takeSamples();

  // Blocks until a sample is available or `timeout` passes (wall time, inside
  // DDS). For loops that run in their own process; simulation steps call
  // takeAll() on their own clock instead. True when data is available.
  bool waitForData(std::chrono::nanoseconds timeout);

  int matchedWriterCount() const;
  // Matched writers whose liveliness lease has not run out: a killed
  // writer's process drops out of this within its lease (1 s by default),
  // long before its participant is unmatched.
  int aliveWriterCount() const;
  std::uint64_t rejectedSampleCount() const;
  const char* topicName() const;

 private:
  struct Implementation;
  std::unique_ptr<Implementation> implementation_;
};

extern template class BusReader<SkillGoal>;
extern template class BusReader<SkillStatus>;
extern template class BusReader<VehicleStateMessage>;
extern template class BusReader<DetectionMessage>;
extern template class BusReader<SensorTruthMessage>;

using SkillGoalReader = BusReader<SkillGoal>;
using SkillStatusReader = BusReader<SkillStatus>;
using VehicleStateReader = BusReader<VehicleStateMessage>;
using DetectionReader = BusReader<DetectionMessage>;
using SensorTruthReader = BusReader<SensorTruthMessage>;

}  // namespace bondline::bus
