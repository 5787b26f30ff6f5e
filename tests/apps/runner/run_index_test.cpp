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

// A sweep's page: a row per point with its figures, linking the point's own
// page, run.json and telemetry; the sweep's plots inline; every file linked.
TEST(RunIndex, GivenASweepThenThePageHasARowPerPointLinkingItsReportAndTheSweepPlotsInline) {
  SweepReport sweep;
  sweep.scenario = "stiffness <sweep>";
  sweep.parameter = "stiffness";
  sweep.outcome = "failed";
  sweep.files = {"sweep_force.gp", "sweep_force.png", "sweep_stiffness.csv", "sweep_stiffness.png"};
  const auto point = [](double value, const std::string& folder, bool contact_made) {
    SweepRun run;
    run.value = value;
    run.folder = folder;
    run.report.outcome = contact_made ? "completed" : "failed";
    run.report.reason = contact_made ? "" : "no contact within 60 s";
    run.report.files = {"telemetry_manipulator.csv", "force_manipulator.png"};
    VehicleReport vehicle;
    vehicle.id = "manipulator";
    ContactReport contact;
    contact.contact_made = contact_made;
    contact.force_mean_error_pct = -1.234;
    contact.force_std_n = 0.0456;
    contact.settling_time_s = 1.5;
    contact.contact_point_error_m = 0.0021;
    contact.stiffness_estimate_kind = value > 1e4 ? "lower_bound" : "estimate";
    contact.stiffness_estimate_n_per_m = 1020.0;
    contact.stiffness_lower_bound_n_per_m = 31000.0;
    contact.stiffness_true_n_per_m = value;
    vehicle.contact = contact;
    run.report.vehicles = {vehicle};
    return run;
  };
  sweep.runs = {point(1e3, "stiffness_1000", true), point(1e5, "stiffness_100000", true),
                point(1e2, "stiffness_100", false)};

  const std::string page = sweepIndexHtml(sweep);
  EXPECT_THAT(page, HasSubstr("<title>stiffness &lt;sweep&gt; sweep</title>"));
  EXPECT_THAT(page, HasSubstr("<h1>stiffness &lt;sweep&gt;: <span class=\"failed\">failed</span></h1>"));
  EXPECT_THAT(page, HasSubstr("3 runs sweeping stiffness"));
  EXPECT_THAT(page, HasSubstr("<th>stiffness</th><th>outcome</th>"));
  EXPECT_THAT(page, HasSubstr("<tr><td>1000</td><td><span class=\"completed\">completed</span></td><td>-1.23</td>"
                              "<td>0.046</td><td>1.50</td>"));
  EXPECT_THAT(page, HasSubstr("<td>2.1</td><td>1.02e+03 (true 1e+03)</td>"));  // placement mm, the estimate
  EXPECT_THAT(page, HasSubstr("<td>at least 3.1e+04 (true 1e+05)</td>"));
  EXPECT_THAT(page, HasSubstr("failed</span>: no contact within 60 s</td><td>&ndash;</td>"));
  for (const char* folder : {"stiffness_1000", "stiffness_100000", "stiffness_100"}) {
    const std::string name = folder;
    EXPECT_THAT(page, HasSubstr("<a href=\"" + name + "/index.html\">report</a>")) << name;
    EXPECT_THAT(page, HasSubstr("<a href=\"" + name + "/run.json\">run.json</a>")) << name;
    EXPECT_THAT(page, HasSubstr("<a href=\"" + name + "/telemetry_manipulator.csv\">")) << name;
  }
  EXPECT_THAT(page, HasSubstr("<img src=\"sweep_force.png\""));
  EXPECT_THAT(page, HasSubstr("<img src=\"sweep_stiffness.png\""));
  EXPECT_THAT(page, Not(HasSubstr("<img src=\"stiffness_1000/force_manipulator.png\"")));  // on the point's page
  EXPECT_THAT(page, HasSubstr("<a href=\"sweep.json\">"));
  EXPECT_THAT(page, HasSubstr("<a href=\"sweep_stiffness.csv\">"));
  EXPECT_THAT(page, Not(HasSubstr("http")));
}

}  // namespace
}  // namespace bondline::runner
