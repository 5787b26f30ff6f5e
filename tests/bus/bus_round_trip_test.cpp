// Every message type through DDS and back in one process, over loopback: two
// participants (an orchestrator and an agent) in one pinned domain.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <limits>
#include <map>
#include <memory>

#include "bondline/bus/bus_participant.hpp"
#include "bondline/bus/bus_reader.hpp"
#include "bondline/bus/bus_writer.hpp"
#include "bus/bus_test_support.hpp"

namespace {

using namespace bondline;
using namespace bondline::bus;
using bondline::bus::testing::pollUntil;
using bondline::bus::testing::testDomainId;
using ::testing::HasSubstr;

constexpr double kMatchTimeout_s = 5.0;
constexpr double kDeliveryTimeout_s = 5.0;

class BusRoundTripTest : public ::testing::Test {
 protected:
  BusDomain domain_{testDomainId()};
  BusParticipant orchestrator_{domain_, {"orchestrator"}};
  BusParticipant agent_{domain_, {"agent"}};
};

// Takes from `reader` until `count` messages arrived or the timeout passed.
template <typename Message>
std::vector<Message> receive(BusReader<Message>& reader, std::size_t count) {
  std::vector<Message> received;
  pollUntil(
      [&] {
        for (Message& message : reader.takeAll()) received.push_back(std::move(message));
        return received.size() >= count;
      },
      kDeliveryTimeout_s);
  return received;
}

template <typename Writer, typename Reader>
void waitForMatch(const Writer& writer, const Reader& reader) {
  ASSERT_TRUE(pollUntil([&] { return writer.matchedReaderCount() > 0 && reader.matchedWriterCount() > 0; },
                        kMatchTimeout_s))
      << writer.topicName() << ": no match within " << kMatchTimeout_s << " s";
}

void expectEqual(const Vector3& actual, const Vector3& expected) {
  EXPECT_EQ(actual.x(), expected.x());
  EXPECT_EQ(actual.y(), expected.y());
  EXPECT_EQ(actual.z(), expected.z());
}

TEST_F(BusRoundTripTest, GivenAGoalWhenPublishedThenEveryFieldArrives) {
  SkillGoalWriter writer(orchestrator_);
  SkillGoalReader reader(agent_);
  waitForMatch(writer, reader);
  SkillGoal goal;
  goal.vehicle_id = "manipulator";
  goal.goal_id = 0xFFFF'FFFF'0000'0001ULL;  // all 64 bits survive
  goal.kind = SkillKind::hold;
  goal.cancel = true;
  goal.target = Vector3(6.0, -1.25, 4.5);
  goal.normal = Vector3(-0.6, 0.0, -0.8);  // a unit vector, exactly representable
  goal.yaw = -3.0;
  goal.force_n = 5.0;
  goal.duration_s = 300.0;
  goal.speed = 0.25;
  goal.camera_on = true;
  goal.keep_payload = true;
  ASSERT_TRUE(writer.publish(goal).ok());
  const std::vector<SkillGoal> received = receive(reader, 1);
  ASSERT_EQ(received.size(), 1u);
  const SkillGoal& got = received.front();
  EXPECT_EQ(got.vehicle_id, goal.vehicle_id);
  EXPECT_EQ(got.goal_id, goal.goal_id);
  EXPECT_EQ(got.kind, goal.kind);
  EXPECT_EQ(got.cancel, goal.cancel);
  expectEqual(got.target, goal.target);
  expectEqual(got.normal, goal.normal);
  EXPECT_DOUBLE_EQ(got.normal.norm(), 1.0);
  EXPECT_EQ(got.yaw, goal.yaw);
  EXPECT_EQ(got.force_n, goal.force_n);
  EXPECT_EQ(got.duration_s, goal.duration_s);
  EXPECT_EQ(got.speed, goal.speed);
  EXPECT_TRUE(got.camera_on);
  EXPECT_FALSE(got.spray_on);
  EXPECT_TRUE(got.keep_payload);
}

TEST_F(BusRoundTripTest, GivenEverySkillKindAndStateThenEachMapsToItself) {
  SkillStatusWriter writer(agent_);
  BusReader<SkillStatus> reader(orchestrator_);
  waitForMatch(writer, reader);
  // 11 kinds x 5 states = 55 statuses, over 11 vehicle ids so that the keep-
  // last-8 history per vehicle holds all 5 states of each.
  std::vector<SkillStatus> sent;
  for (int kind = 0; kind <= static_cast<int>(SkillKind::land); ++kind) {
    for (int state = 0; state <= static_cast<int>(SkillState::cancelled); ++state) {
      SkillStatus status;
      status.vehicle_id = std::string("vehicle_") + skillKindName(static_cast<SkillKind>(kind));
      status.goal_id = static_cast<std::uint64_t>(kind * 10 + state);
      status.kind = static_cast<SkillKind>(kind);
      status.state = static_cast<SkillState>(state);
      status.progress = 0.125 * state;
      status.remaining_s = 299.5 - state;
      status.agent_time_s = 1000.0 + kind;
      status.reason = state == 3 ? "contact lost for 2.5 s (limit 1 s)" : "";
      status.failure = state == 3 ? SkillFailure::contact_lost : SkillFailure::none;
      ASSERT_TRUE(writer.publish(status).ok());
      sent.push_back(status);
    }
  }
  const std::vector<SkillStatus> received = receive(reader, sent.size());
  ASSERT_EQ(received.size(), sent.size());
  for (const SkillStatus& expected : sent) {
    const auto match = std::find_if(received.begin(), received.end(), [&](const SkillStatus& status) {
      return status.vehicle_id == expected.vehicle_id && status.goal_id == expected.goal_id;
    });
    ASSERT_NE(match, received.end()) << expected.vehicle_id << " goal " << expected.goal_id;
    EXPECT_EQ(match->kind, expected.kind);
    EXPECT_EQ(match->state, expected.state);
    EXPECT_EQ(match->progress, expected.progress);
    EXPECT_EQ(match->remaining_s, expected.remaining_s);
    EXPECT_EQ(match->agent_time_s, expected.agent_time_s);
    EXPECT_EQ(match->reason, expected.reason);
    EXPECT_EQ(match->failure, expected.failure);
  }
}

VehicleStateMessage stateOf(const std::string& vehicle_id, double offset) {
  VehicleStateMessage state;
  state.vehicle_id = vehicle_id;
  state.time_s = 12.5 + offset;
  state.pose.position = Vector3(1.0 + offset, 2.0, 3.0);
  state.pose.orientation = quaternionFromEuler(0.05, -0.1, 1.5 + offset);
  state.twist.linear = Vector3(0.1, -0.2, 0.3 + offset);
  state.twist.angular = Vector3(-0.01, 0.02, -0.03);
  state.state_of_charge = 0.5 + 0.1 * offset;
  state.remaining_flight_time_s = 900.0 - offset;
  state.joint_positions = Vector3(-0.151, 0.953, -0.803 + offset);
  state.filtered_force_world = Vector3(4.9 + offset, 0.1, -0.2);
  state.in_contact = offset > 0.0;
  state.armed = true;
  state.active_skill = offset > 0.0 ? SkillKind::hold : SkillKind::spray;
  state.active_goal_id = 7 + static_cast<std::uint64_t>(offset);
  if (offset > 0.0) {
    // The failsafe's account (the manipulator), once still backing off.
    state.unattended = UnattendedDetach{7, SkillKind::hold, 40.25, 48.25, std::nullopt, true};
  }
  return state;
}

void expectSameState(const VehicleStateMessage& got, const VehicleStateMessage& expected) {
  EXPECT_EQ(got.vehicle_id, expected.vehicle_id);
  EXPECT_EQ(got.time_s, expected.time_s);
  expectEqual(got.pose.position, expected.pose.position);
  EXPECT_EQ(got.pose.orientation.coeffs(), expected.pose.orientation.coeffs());
  EXPECT_NEAR(got.pose.orientation.norm(), 1.0, 1e-15);
  expectEqual(got.twist.linear, expected.twist.linear);
  expectEqual(got.twist.angular, expected.twist.angular);
  EXPECT_EQ(got.state_of_charge, expected.state_of_charge);
  EXPECT_EQ(got.remaining_flight_time_s, expected.remaining_flight_time_s);
  expectEqual(got.joint_positions, expected.joint_positions);
  expectEqual(got.filtered_force_world, expected.filtered_force_world);
  EXPECT_EQ(got.in_contact, expected.in_contact);
  EXPECT_EQ(got.armed, expected.armed);
  EXPECT_EQ(got.active_skill, expected.active_skill);
  EXPECT_EQ(got.active_goal_id, expected.active_goal_id);
  ASSERT_EQ(got.unattended.has_value(), expected.unattended.has_value());
  if (expected.unattended) {
    EXPECT_EQ(got.unattended->after_goal_id, expected.unattended->after_goal_id);
    EXPECT_EQ(got.unattended->after_kind, expected.unattended->after_kind);
    EXPECT_EQ(got.unattended->goal_end_s, expected.unattended->goal_end_s);
    EXPECT_EQ(got.unattended->start_s, expected.unattended->start_s);
    EXPECT_EQ(got.unattended->end_s, expected.unattended->end_s);
    EXPECT_EQ(got.unattended->released_payload, expected.unattended->released_payload);
  }
}

TEST_F(BusRoundTripTest, GivenTwoVehiclesStatesThenEachArrivesUnderItsOwnKey) {
  VehicleStateWriter writer(agent_);
  VehicleStateReader reader(orchestrator_);
  waitForMatch(writer, reader);
  const VehicleStateMessage sprayer = stateOf("sprayer", 0.0);
  const VehicleStateMessage manipulator = stateOf("manipulator", 1.0);
  // Best-effort: published again until both arrived (bounded by the timeout).
  std::map<std::string, VehicleStateMessage> latest;
  ASSERT_TRUE(pollUntil(
      [&] {
        EXPECT_TRUE(writer.publish(sprayer).ok());
        EXPECT_TRUE(writer.publish(manipulator).ok());
        for (VehicleStateMessage& state : reader.takeAll()) latest[state.vehicle_id] = state;
        return latest.size() == 2;
      },
      kDeliveryTimeout_s, std::chrono::milliseconds(20)));
  expectSameState(latest.at("sprayer"), sprayer);
  expectSameState(latest.at("manipulator"), manipulator);
}

TEST_F(BusRoundTripTest, GivenADetectionThenEveryFieldArrives) {
  DetectionWriter writer(agent_);
  DetectionReader reader(orchestrator_);
  waitForMatch(writer, reader);
  DetectionMessage detection{"manipulator", 42.25, Vector3(6.0, 0.3, 4.1), Vector3(-1.0, 0.0, 0.0), 0.045, -3, true};
  ASSERT_TRUE(writer.publish(detection).ok());
  const std::vector<DetectionMessage> received = receive(reader, 1);
  ASSERT_EQ(received.size(), 1u);
  EXPECT_EQ(received[0].vehicle_id, detection.vehicle_id);
  EXPECT_EQ(received[0].time_s, detection.time_s);
  expectEqual(received[0].position, detection.position);
  expectEqual(received[0].normal, detection.normal);
  EXPECT_EQ(received[0].radius_m, detection.radius_m);
  EXPECT_EQ(received[0].track_id, detection.track_id);
  EXPECT_EQ(received[0].locked, detection.locked);
}

TEST_F(BusRoundTripTest, GivenASensorTruthRecordThenEveryFieldArrivesAndAbsentFiguresStayAbsent) {
  SensorTruthWriter writer(agent_);
  SensorTruthReader reader(orchestrator_);
  waitForMatch(writer, reader);
  SensorTruthMessage measured;
  measured.vehicle_id = "manipulator";
  measured.release_index = 2;
  measured.time_s = 88.5;
  measured.sensor = "accelerometer";
  measured.bond_formed = true;
  measured.position = Vector3(6.0, 0.001, 3.002);
  measured.axis = Vector3(1.0, 0.0, 0.0);
  measured.face = 4;
  measured.orientation_dot = 0.99998;
  measured.placement_depth_m = -0.0001;
  measured.placement_error_m = 0.0011;
  measured.paint_centroid = Vector3(6.0, 0.0, 3.001);
  SensorTruthMessage failed = measured;
  failed.release_index = 3;
  failed.bond_formed = false;
  failed.bond_reason = "no paint under the sensor";
  failed.face = -1;
  failed.orientation_dot.reset();
  failed.placement_depth_m.reset();
  failed.placement_error_m.reset();
  failed.paint_centroid.reset();
  ASSERT_TRUE(writer.publish(measured).ok());
  ASSERT_TRUE(writer.publish(failed).ok());
  const std::vector<SensorTruthMessage> received = receive(reader, 2);
  ASSERT_EQ(received.size(), 2u);
  EXPECT_EQ(received[0].release_index, 2u);
  EXPECT_TRUE(received[0].bond_formed);
  EXPECT_EQ(received[0].sensor, "accelerometer");
  expectEqual(received[0].position, measured.position);
  expectEqual(received[0].axis, measured.axis);
  EXPECT_EQ(received[0].face, 4);
  EXPECT_EQ(received[0].orientation_dot, measured.orientation_dot);
  EXPECT_EQ(received[0].placement_depth_m, measured.placement_depth_m);
  EXPECT_EQ(received[0].placement_error_m, measured.placement_error_m);
  ASSERT_TRUE(received[0].paint_centroid);
  expectEqual(*received[0].paint_centroid, *measured.paint_centroid);
  EXPECT_EQ(received[1].bond_reason, "no paint under the sensor");
  EXPECT_FALSE(received[1].orientation_dot);
  EXPECT_FALSE(received[1].placement_error_m);
  EXPECT_FALSE(received[1].paint_centroid);
  EXPECT_EQ(received[1].face, -1);
}

TEST_F(BusRoundTripTest, GivenAReaderForOneVehicleThenOtherVehiclesGoalsAreNotDelivered) {
  SkillGoalWriter writer(orchestrator_);
  SkillGoalReader sprayer_goals(agent_, {"sprayer"});
  waitForMatch(writer, sprayer_goals);
  SkillGoal for_manipulator;
  for_manipulator.vehicle_id = "manipulator";
  for_manipulator.goal_id = 1;
  for_manipulator.kind = SkillKind::approach;
  SkillGoal for_sprayer = for_manipulator;
  for_sprayer.vehicle_id = "sprayer";
  for_sprayer.goal_id = 2;
  for_sprayer.kind = SkillKind::spray;
  ASSERT_TRUE(writer.publish(for_manipulator).ok());
  ASSERT_TRUE(writer.publish(for_sprayer).ok());
  const std::vector<SkillGoal> received = receive(sprayer_goals, 1);
  ASSERT_EQ(received.size(), 1u);
  EXPECT_EQ(received[0].vehicle_id, "sprayer");
  EXPECT_EQ(received[0].goal_id, 2u);
  // Dropped, not late: one writer, reliable, delivers in the order written, so
  // once a sprayer goal written after another manipulator goal has arrived,
  // that manipulator goal has arrived too (no later manipulator sample can
  // replace it in the keep-last-1 history). A reader that let it through would
  // hand it over by then; a fixed sleep could only hope so.
  SkillGoal late_for_manipulator = for_manipulator;
  late_for_manipulator.goal_id = 3;
  SkillGoal sentinel = for_sprayer;
  sentinel.goal_id = 4;
  ASSERT_TRUE(writer.publish(late_for_manipulator).ok());
  ASSERT_TRUE(writer.publish(sentinel).ok());
  std::vector<SkillGoal> after;
  ASSERT_TRUE(pollUntil(
      [&] {
        for (SkillGoal& goal : sprayer_goals.takeAll()) after.push_back(std::move(goal));
        return !after.empty() && after.back().goal_id == 4u;
      },
      kDeliveryTimeout_s))
      << "the sentinel did not arrive";
  for (const SkillGoal& goal : after) {
    EXPECT_EQ(goal.vehicle_id, "sprayer") << "goal " << goal.goal_id;
    EXPECT_NE(goal.goal_id, 3u);
  }
}

TEST_F(BusRoundTripTest, GivenGoalsFasterThanTheAgentPollsThenTheLatestGoalWins) {
  SkillGoalWriter writer(orchestrator_);
  SkillGoalReader reader(agent_);
  waitForMatch(writer, reader);
  SkillGoal goal;
  goal.vehicle_id = "manipulator";
  goal.kind = SkillKind::go_to;
  for (std::uint64_t id = 1; id <= 20; ++id) {
    goal.goal_id = id;
    ASSERT_TRUE(writer.publish(goal).ok());
  }
  std::vector<std::uint64_t> ids;
  pollUntil(
      [&] {
        for (const SkillGoal& received : reader.takeAll()) ids.push_back(received.goal_id);
        return !ids.empty() && ids.back() == 20;
      },
      kDeliveryTimeout_s);
  ASSERT_FALSE(ids.empty());
  EXPECT_EQ(ids.back(), 20u);
  EXPECT_TRUE(std::is_sorted(ids.begin(), ids.end()));
}

TEST_F(BusRoundTripTest, GivenAGoalAndStatusesWrittenBeforeTheReaderExistedThenALateJoinerGetsThem) {
  SkillGoalWriter goal_writer(orchestrator_);
  SkillStatusWriter status_writer(agent_);
  SkillGoal goal;
  goal.vehicle_id = "sprayer";
  goal.goal_id = 11;
  goal.kind = SkillKind::spray;
  goal.duration_s = 8.0;
  ASSERT_TRUE(goal_writer.publish(goal).ok());
  for (const SkillState state : {SkillState::accepted, SkillState::running, SkillState::succeeded}) {
    ASSERT_TRUE(status_writer.publish({"sprayer", 11, SkillKind::spray, state, 0.5, 0.0, 3.0, SkillFailure::none, ""}).ok());
  }
  // Transient-local: readers created afterwards still get the goal and, in
  // order, every status the writer's keep-last-8 history holds.
  SkillGoalReader late_goals(agent_);
  SkillStatusReader late_statuses(orchestrator_);
  const std::vector<SkillGoal> goals = receive(late_goals, 1);
  ASSERT_EQ(goals.size(), 1u);
  EXPECT_EQ(goals[0].goal_id, 11u);
  EXPECT_EQ(goals[0].duration_s, 8.0);
  const std::vector<SkillStatus> statuses = receive(late_statuses, 3);
  ASSERT_EQ(statuses.size(), 3u);
  EXPECT_EQ(statuses[0].state, SkillState::accepted);
  EXPECT_EQ(statuses[1].state, SkillState::running);
  EXPECT_EQ(statuses[2].state, SkillState::succeeded);
}

TEST_F(BusRoundTripTest, GivenAnInvalidMessageThenItIsNotSentAndTheResultSaysWhy) {
  SkillGoalWriter goal_writer(orchestrator_);
  SkillStatusWriter status_writer(agent_);
  VehicleStateWriter state_writer(agent_);
  SkillGoal goal;
  goal.vehicle_id = "manipulator";
  goal.target.y() = std::numeric_limits<double>::quiet_NaN();
  Status<BusCode> result = goal_writer.publish(goal);
  EXPECT_EQ(result.code(), BusCode::invalid_message);
  EXPECT_THAT(result.message(), HasSubstr("target is not finite"));

  goal.target.y() = 0.0;
  goal.vehicle_id = std::string(64, 'v');
  result = goal_writer.publish(goal);
  EXPECT_EQ(result.code(), BusCode::invalid_message);
  EXPECT_THAT(result.message(), HasSubstr("vehicle_id is 64 characters, at most 63 fit"));

  goal.vehicle_id.clear();
  EXPECT_THAT(goal_writer.publish(goal).message(), HasSubstr("vehicle_id is empty"));

  goal.vehicle_id = "manipulator";
  goal.kind = static_cast<SkillKind>(200);
  EXPECT_THAT(goal_writer.publish(goal).message(), HasSubstr("not a known SkillKind"));

  SkillStatus status{"manipulator", 1, SkillKind::hold, SkillState::failed, 0.0, 0.0, 0.0, SkillFailure::contact_lost, std::string(256, 'r')};
  EXPECT_THAT(status_writer.publish(status).message(), HasSubstr("reason is 256 characters, at most 255 fit"));
  status.reason = std::string(255, 'r');
  EXPECT_TRUE(status_writer.publish(status).ok());

  VehicleStateMessage state = stateOf("sprayer", 0.0);
  state.pose.orientation.w() = std::numeric_limits<double>::infinity();
  EXPECT_THAT(state_writer.publish(state).message(), HasSubstr("pose.orientation is not finite"));
}

TEST_F(BusRoundTripTest, GivenAnInvalidLivelinessLeaseThenTheWriterIsRefused) {
  for (const double lease : {0.0, -1.0, std::numeric_limits<double>::infinity()}) {
    try {
      VehicleStateWriter writer(agent_, {lease});
      ADD_FAILURE() << "lease " << lease << " accepted";
    } catch (const BusError& error) {
      EXPECT_THAT(error.what(), HasSubstr("liveliness lease must be finite and > 0 s"));
    }
  }
}

TEST_F(BusRoundTripTest, GivenASecondDomainWithTheSameIdThenTheErrorNamesTheDdsCallAndCode) {
  try {
    BusDomain second(domain_.id());
    ADD_FAILURE() << "a second domain " << domain_.id() << " was created";
  } catch (const BusError& error) {
    EXPECT_EQ(error.call(), "dds_create_domain");
    EXPECT_LT(error.returnCode(), 0);
    EXPECT_THAT(error.what(), HasSubstr("Precondition Not Met (-4)"));
  }
  EXPECT_THROW(BusDomain(kMaxDomainId + 1), BusError);
}

TEST_F(BusRoundTripTest, GivenObjectsDestroyedInAnyOrderThenNothingBreaks) {
  auto domain = std::make_unique<BusDomain>(std::move(domain_));
  auto participant = std::make_unique<BusParticipant>(*domain);
  auto writer = std::make_unique<SkillGoalWriter>(*participant);
  participant.reset();
  domain.reset();  // the writer still holds both
  SkillGoal goal;
  goal.vehicle_id = "sprayer";
  EXPECT_TRUE(writer->publish(goal).ok());
  writer.reset();
}

}  // namespace
