#pragma once
// Typed writers for the four mission messages. Each writer has its own topic
// entity and the QoS of its topic (bus/src/qos_profiles.cpp):
//   SkillGoal    reliable, transient-local, keep last 1 per vehicle (the latest goal wins)
//   SkillStatus  reliable, transient-local, keep last 8 per vehicle
//   VehicleState best-effort, volatile,     keep last 1 per vehicle
//   Detection    reliable, transient-local, keep last 1 per vehicle
// Every writer asserts its liveliness automatically (DDS threads, not the
// caller) with a finite lease: when its process dies, readers see its
// instances go NOT_ALIVE_NO_WRITERS after the lease -- VehicleHealthMonitor
// reads that on the state topic.
//
// publish() validates first (finite numbers, non-empty vehicle id, strings
// within their bounds, known enums) and never truncates; it does not block
// (keep-last histories never fill up).
#include <cstdint>
#include <memory>
#include <string>

#include "bondline/bus/bus_error.hpp"
#include "bondline/bus/bus_participant.hpp"
#include "bondline/core/mission_messages.hpp"
#include "bondline/core/truth_messages.hpp"

namespace bondline::bus {

inline constexpr double kDefaultLivelinessLeaseSeconds = 1.0;

struct WriterOptions {
  // s, > 0 and finite. Shorter detects a dead process sooner and costs more
  // liveliness traffic; 1 s gives loss detection in ~1-1.5 s.
  double liveliness_lease_s = kDefaultLivelinessLeaseSeconds;
};

template <typename Message>
class BusWriter {
 public:
  // Throws BusError when the options are invalid or a DDS call fails.
  explicit BusWriter(const BusParticipant& participant, const WriterOptions& options = {});
  ~BusWriter();  // unregisters and disposes this writer's instances: a clean exit
  BusWriter(BusWriter&&) noexcept;
  BusWriter& operator=(BusWriter&&) noexcept;
  BusWriter(const BusWriter&) = delete;
  BusWriter& operator=(const BusWriter&) = delete;

  Status<BusCode> publish(const Message& message);

  // Readers currently matched (discovery is asynchronous: right after
  // construction this is usually 0). Throws BusError when DDS fails.
  int matchedReaderCount() const;
  const char* topicName() const;

 private:
  struct Implementation;
  std::unique_ptr<Implementation> implementation_;
};

extern template class BusWriter<SkillGoal>;
extern template class BusWriter<SkillStatus>;
extern template class BusWriter<VehicleStateMessage>;
extern template class BusWriter<DetectionMessage>;
extern template class BusWriter<SensorTruthMessage>;

using SkillGoalWriter = BusWriter<SkillGoal>;
using SkillStatusWriter = BusWriter<SkillStatus>;
using VehicleStateWriter = BusWriter<VehicleStateMessage>;
using DetectionWriter = BusWriter<DetectionMessage>;
using SensorTruthWriter = BusWriter<SensorTruthMessage>;

}  // namespace bondline::bus
