// The run folder's index.html: every figure and file name escaped, every file
// linked, every plot inline.
#include "bondline/runner/run_index.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace bondline::runner {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

TEST(RunIndex, GivenAReportThenThePageShowsItsFiguresLinksEveryFileAndShowsThePlotsInline) {
  RunReport report;
  report.scenario = "pier <east> & co";
  report.outcome = "failed";
  report.reason = "mission m1 failed: contact lost";
  report.sim_time_s = 361.1;
  report.real_time_factor = 110.0;
  MissionRunReport mission;
  mission.id = "m1";
  mission.outcome = "failed";
  mission.bond = "failed";
  mission.bond_reason = "force outside the window";
  mission.placement_error_m = 0.00074;
  mission.max_impact_n = 8.4;
  mission.phases = {{"approach", 29.8, 34.0}};
  report.missions = {mission};
  VehicleReport vehicle;
  vehicle.id = "manipulator";
  vehicle.type = "manipulator";
  report.vehicles = {vehicle};
  report.files = {"telemetry_manipulator.csv", "trajectory.png", "cure_a&b.png"};

  const std::string page = runIndexHtml(report);
  EXPECT_THAT(page, HasSubstr("<title>pier &lt;east&gt; &amp; co run</title>"));
  EXPECT_THAT(page, Not(HasSubstr("<east>")));
  EXPECT_THAT(page, HasSubstr("class=\"failed\""));
  EXPECT_THAT(page, HasSubstr("mission m1 failed: contact lost"));
  EXPECT_THAT(page, HasSubstr("<td>0.74</td>"));  // placement in mm
  EXPECT_THAT(page, HasSubstr("<td>8.4</td>"));   // max impact
  EXPECT_THAT(page, HasSubstr("force outside the window"));
  EXPECT_THAT(page, HasSubstr("approach 29.8&ndash;34.0 s"));
  EXPECT_THAT(page, HasSubstr("<a href=\"run.json\">"));
  EXPECT_THAT(page, HasSubstr("<a href=\"telemetry_manipulator.csv\">"));
  EXPECT_THAT(page, HasSubstr("<img src=\"trajectory.png\""));
  EXPECT_THAT(page, HasSubstr("<img src=\"cure_a&amp;b.png\""));
  EXPECT_THAT(page, Not(HasSubstr("<img src=\"telemetry")));
  EXPECT_THAT(page, Not(HasSubstr("http")));  // nothing off the folder
}

}  // namespace
}  // namespace bondline::runner
