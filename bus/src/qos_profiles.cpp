// The QoS profiles of the bus, all here.
//
// Commands (SkillGoal): reliable, transient-local, keep last 1 per vehicle.
//   A goal is a setpoint for the vehicle's behaviour: a new goal pre-empts the
//   running one, so the latest goal per vehicle is the only one that matters,
//   and reliable keep-last-1 delivers exactly that even when goals follow each
//   other faster than the agent polls. Transient-local: an agent whose reader
//   matches after the goal was written (discovery takes tens of ms; an agent
//   process started late) still gets its current goal. An agent must compare
//   goal ids -- a restarted agent is handed the last goal again.
// Status (SkillStatus): reliable, transient-local, keep last 8 per vehicle.
//   Every transition reaches the orchestrator in bursts of up to 8 per poll;
//   the final state is always the latest. A restarted orchestrator gets each
//   vehicle's recent statuses (issue 7 reconciles in-flight goals from them).
// State (VehicleState): best-effort, volatile, keep last 1 per vehicle.
//   Periodic and superseded by the next sample; a lost one is not worth a
//   retransmission that arrives after its successor.
// Detections: reliable, transient-local, keep last 1 per vehicle.
//   The blob estimate is refined continuously; the latest one (in particular
//   the first `locked` one) must arrive, also at a late joiner.
//
// Sensor truth (reports only): reliable, transient-local, keep last 8 per
//   vehicle. Each sample is one released sensor, final once measured; a
//   service that (re)starts later still gets the recent ones.
//
// Liveliness: every writer is AUTOMATIC with a finite lease (default 1 s,
// WriterOptions): Cyclone's own threads assert it, so a busy agent loop
// cannot starve it, and a killed process is noticed once the lease runs out.
// Readers request AUTOMATIC with an infinite lease, which matches any writer.
#include "qos_profiles.hpp"

#include <cmath>

namespace bondline::bus::detail {
namespace {

struct Profile {
  dds_reliability_kind_t reliability;
  dds_durability_kind_t durability;
  int history_depth;
};

Profile profileOf(TopicKind kind) {
  switch (kind) {
    case TopicKind::skill_goal: return {DDS_RELIABILITY_RELIABLE, DDS_DURABILITY_TRANSIENT_LOCAL, 1};
    case TopicKind::skill_status: return {DDS_RELIABILITY_RELIABLE, DDS_DURABILITY_TRANSIENT_LOCAL, 8};
    case TopicKind::vehicle_state: return {DDS_RELIABILITY_BEST_EFFORT, DDS_DURABILITY_VOLATILE, 1};
    case TopicKind::detection: return {DDS_RELIABILITY_RELIABLE, DDS_DURABILITY_TRANSIENT_LOCAL, 1};
    case TopicKind::sensor_truth: return {DDS_RELIABILITY_RELIABLE, DDS_DURABILITY_TRANSIENT_LOCAL, 8};
  }
  return {DDS_RELIABILITY_RELIABLE, DDS_DURABILITY_VOLATILE, 1};
}

// Only reached with keep-last histories, which never block a write: this
// bounds dds_write should a resource limit ever be added.
constexpr dds_duration_t kMaxBlockingTime = DDS_MSECS(100);

QosPointer baseQos(TopicKind kind) {
  const Profile profile = profileOf(kind);
  QosPointer qos(dds_create_qos());
  dds_qset_reliability(qos.get(), profile.reliability, kMaxBlockingTime);
  dds_qset_durability(qos.get(), profile.durability);
  dds_qset_history(qos.get(), DDS_HISTORY_KEEP_LAST, profile.history_depth);
  // What a transient-local writer keeps for late joiners: Cyclone sizes it from
  // the durability service's history (default keep last 1), not from `history`.
  dds_qset_durability_service(qos.get(), 0, DDS_HISTORY_KEEP_LAST, profile.history_depth, DDS_LENGTH_UNLIMITED,
                              DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED);
  return qos;
}

}  // namespace

QosPointer topicQos(TopicKind kind) { return baseQos(kind); }

QosPointer writerQos(TopicKind kind, double liveliness_lease_s) {
  QosPointer qos = baseQos(kind);
  const auto lease = static_cast<dds_duration_t>(std::llround(liveliness_lease_s * 1e9));
  dds_qset_liveliness(qos.get(), DDS_LIVELINESS_AUTOMATIC, lease);
  // No automatic dispose: Cyclone applies it also when a writer's lease
  // expires, and a dead process would look like a clean exit. BusWriter's
  // destructor disposes explicitly instead, so readers see NOT_ALIVE_DISPOSED
  // for a clean exit and NOT_ALIVE_NO_WRITERS for a lost writer (measured).
  dds_qset_writer_data_lifecycle(qos.get(), false);
  return qos;
}

QosPointer readerQos(TopicKind kind) {
  QosPointer qos = baseQos(kind);
  dds_qset_liveliness(qos.get(), DDS_LIVELINESS_AUTOMATIC, DDS_INFINITY);
  return qos;
}

}  // namespace bondline::bus::detail
