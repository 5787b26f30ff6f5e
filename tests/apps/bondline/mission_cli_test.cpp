// `bondline mission ...` as a user runs it, against a fake-backed server on
// a free loopback port.
#include <gmock/gmock.h>

#include <future>
#include <thread>

#include "support/api_test_support.hpp"
#include "support/child_process.hpp"

namespace bondline::testing {
namespace {

using ::testing::HasSubstr;

std::string server(const ServedFake& fake) { return "--server http://127.0.0.1:" + std::to_string(fake.port); }

TEST(MissionCli, SubmitGetListAndCommands) {
  ServedFake fake;
  const std::string at = server(fake);
  const CommandResult submitted = runBondline(
      "mission " + at + " submit --site pier-wall --force 5 --cure 30 --worklife 600 --sensor accelerometer");
  ASSERT_EQ(submitted.exit_code, 0) << submitted.output;
  EXPECT_THAT(submitted.output, HasSubstr("m-1: preflight (in_progress)"));
  EXPECT_THAT(submitted.output, HasSubstr("site pier-wall, force 5 N, cure 30 s"));
  const CommandResult coordinates = runBondline("mission " + at +
                                                " --json submit --point 6,1,3 --normal -1,0,0 --force 3 --cure 20 "
                                                "--worklife 500 --sensor strain --id deck-2");
  ASSERT_EQ(coordinates.exit_code, 0) << coordinates.output;
  EXPECT_THAT(coordinates.output, HasSubstr("\"id\":\"deck-2\""));

  fake.service.moveTo("m-1", behaviors::MissionState::cure_hold);
  fake.service.setCureRemaining("m-1", 12.0);
  const CommandResult got = runBondline("mission " + at + " get m-1");
  ASSERT_EQ(got.exit_code, 0) << got.output;
  EXPECT_THAT(got.output, HasSubstr("m-1: cure/hold (in_progress)"));
  EXPECT_THAT(got.output, HasSubstr("12 s left"));
  const CommandResult listed = runBondline("mission " + at + " list --state queued");
  ASSERT_EQ(listed.exit_code, 0) << listed.output;
  EXPECT_THAT(listed.output, HasSubstr("deck-2"));
  EXPECT_THAT(listed.output, ::testing::Not(HasSubstr("m-1 ")));

  EXPECT_EQ(runBondline("mission " + at + " pause m-1").exit_code, 0);
  const CommandResult twice = runBondline("mission " + at + " pause m-1");
  EXPECT_EQ(twice.exit_code, 1);
  EXPECT_THAT(twice.output, HasSubstr("error: 409 conflict: cannot pause: paused already"));
  EXPECT_EQ(runBondline("mission " + at + " resume m-1").exit_code, 0);
  const CommandResult aborted = runBondline("mission " + at + " abort m-1 --reason 'rain coming'");
  ASSERT_EQ(aborted.exit_code, 0) << aborted.output;
  EXPECT_THAT(aborted.output, HasSubstr("aborted): rain coming"));
  EXPECT_EQ(runBondline("mission " + at + " get nope").exit_code, 1);
  // The requeue reaches the service (this fake re-queues nothing: the real
  // one is OrchestratorServiceTest's), its answer shown as any other.
  const CommandResult requeue = runBondline("mission " + at + " requeue m-1 --id m-1-again");
  EXPECT_EQ(requeue.exit_code, 1);
  EXPECT_THAT(requeue.output, HasSubstr("error: 409 conflict: this service does not re-queue missions"));
}

TEST(MissionCli, BadInputExitsTwoNamingEveryField) {
  ServedFake fake;
  const CommandResult refused = runBondline("mission " + server(fake) +
                                            " submit --site nowhere --force 80 --cure 30 --worklife 600 --sensor x");
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_THAT(refused.output, HasSubstr("error: 400 invalid_request"));
  EXPECT_THAT(refused.output, HasSubstr("site: unknown site 'nowhere'"));
  EXPECT_THAT(refused.output, HasSubstr("force_n: must be within [0.1, 50] N, got 80"));
  EXPECT_EQ(runBondline("mission " + server(fake) + " submit --site a --point 1,2,3 --normal 0,0,1").exit_code, 2);
  EXPECT_EQ(runBondline("mission --server ftp://x submit --site a").exit_code, 2);
  EXPECT_EQ(fake.service.missionCount(), 0u);
}

TEST(MissionCli, UnreachableServerExitsThree) {
  ServedFake fake;
  const std::uint16_t port = fake.port;
  fake.server->stop();
  const CommandResult result =
      runBondline("mission --timeout 2 --server http://127.0.0.1:" + std::to_string(port) + " get m-1");
  EXPECT_EQ(result.exit_code, 3);
  EXPECT_THAT(result.output, HasSubstr("cannot connect"));
}

TEST(MissionCli, WatchShowsPhasesAndCureProgressUntilTheEnd) {
  ServedFake fake;
  ASSERT_EQ(fake.post("/v1/missions", validMissionRequest()).status, 201);
  auto watched = std::async(std::launch::async, [&] { return runBondline("mission " + server(fake) + " watch m-1"); });
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  fake.service.setTime(40.0);
  fake.service.moveTo("m-1", behaviors::MissionState::cure_hold);
  fake.service.setTime(52.5);
  fake.service.setCureRemaining("m-1", 17.5);
  fake.service.setTime(90.0);
  fake.service.finish("m-1", behaviors::MissionOutcome::completed);
  ASSERT_EQ(watched.wait_for(std::chrono::seconds(10)), std::future_status::ready);
  const CommandResult result = watched.get();
  EXPECT_EQ(result.exit_code, 0) << result.output;
  EXPECT_THAT(result.output, HasSubstr("m-1 submitted (site pier-wall, force 5 N, cure 30 s)"));
  EXPECT_THAT(result.output, HasSubstr("m-1 queued -> preflight"));
  EXPECT_THAT(result.output, HasSubstr("[    40.0 s] m-1 preflight -> cure/hold"));
  EXPECT_THAT(result.output, HasSubstr("[    52.5 s] m-1 cure/hold: cure 17.5 s of 30 s left (42 % done)"));
  EXPECT_THAT(result.output, HasSubstr("m-1 completed"));

  ASSERT_EQ(fake.post("/v1/missions", validMissionRequest()).status, 201);
  fake.service.finish("m-2", behaviors::MissionOutcome::failed, "vehicle manipulator lost");
  const CommandResult failed = runBondline("mission " + server(fake) + " watch m-2");
  EXPECT_EQ(failed.exit_code, 1);
  EXPECT_THAT(failed.output, HasSubstr("failed: vehicle manipulator lost"));
}

}  // namespace
}  // namespace bondline::testing
