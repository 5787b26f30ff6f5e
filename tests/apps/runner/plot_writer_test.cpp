// The run's plots (apps/runner/src/plot_writer.hpp): gnuplot scripts that read
// the telemetry CSVs by column name, the stiffness sweep's own CSV, and the
// PNGs when gnuplot is installed (scripts/setup.sh installs gnuplot-nox). The
// scripts are checked against the columns the telemetry writer really writes,
// so a renamed column cannot leave a plot silently empty.
#include "plot_writer.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "agents/skills/skill_test_rig.hpp"
#include "support/scratch_directory.hpp"
#include "telemetry_writer.hpp"

namespace bondline::runner {
namespace {

using bondline::testing::RigOptions;
using bondline::testing::SkillRig;

std::string readText(const std::filesystem::path& path) {
  std::ifstream file(path);
  std::stringstream text;
  text << file.rdbuf();
  return text.str();
}

std::vector<std::string> readLines(const std::filesystem::path& path) {
  std::ifstream file(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(file, line);) lines.push_back(line);
  return lines;
}

std::set<std::string> headerOf(const std::filesystem::path& csv) {
  std::ifstream file(csv);
  std::string line;
  std::getline(file, line);
  std::set<std::string> columns;
  std::stringstream stream(line);
  for (std::string column; std::getline(stream, column, ',');) columns.insert(column);
  return columns;
}

// Every column a script names: column('name') and the 'name' of `using 'a':'b'`.
std::set<std::string> columnsNamedIn(const std::string& script) {
  std::set<std::string> names;
  const std::regex column_call(R"(column\('([A-Za-z0-9_]+)'\))");
  for (auto it = std::sregex_iterator(script.begin(), script.end(), column_call); it != std::sregex_iterator(); ++it) {
    names.insert((*it)[1]);
  }
  const std::regex using_named(R"(using '([A-Za-z0-9_]+)':(?:'([A-Za-z0-9_]+)')?)");
  for (auto it = std::sregex_iterator(script.begin(), script.end(), using_named); it != std::sregex_iterator(); ++it) {
    names.insert((*it)[1]);
    if ((*it)[2].matched) names.insert((*it)[2]);
  }
  return names;
}

bool isPng(const std::filesystem::path& path) {
  std::ifstream file(path, std::ios::binary);
  char signature[8] = {};
  file.read(signature, 8);
  return file.gcount() == 8 && std::string(signature + 1, 3) == "PNG" && std::filesystem::file_size(path) > 1000;
}

bool contains(const std::vector<std::string>& list, const std::string& item) {
  return std::find(list.begin(), list.end(), item) != list.end();
}

class PlotWriterTest : public ::testing::Test {
 protected:
  // Real telemetry of both reference vehicles hovering, 200 rows each.
  void writeTelemetry() {
    for (const VehicleType type : {VehicleType::manipulator, VehicleType::sprayer}) {
      RigOptions options;
      options.type = type;
      SkillRig rig(options);
      rig.submit(bondline::testing::goalOf(SkillKind::hover));
      TelemetryWriter writer(scratch_.path("telemetry_" + rig.setup.vehicle.id + ".csv"), rig.setup.vehicle, 9.81);
      ASSERT_TRUE(writer.ok());
      for (int i = 0; i < 200; ++i) {
        rig.step();
        // A truth that moves on every axis, so no plot has an empty range.
        sim::VehicleTruth truth;
        truth.pose = rig.hardware.state().pose;
        truth.pose.position += Vector3(0.01, 0.02, 0.005) * i;
        truth.rotor_speeds.assign(rig.setup.vehicle.airframe.rotors.size(), 600.0);
        truth.force_torque.force_world = Vector3(0.02, -0.01, 0.03) * i;
        writer.write(rig.time(), "hover", rig.agent, truth);
      }
      vehicle_ids_.push_back(rig.setup.vehicle.id);
    }
  }

  void expectNoGnuplotComplaint() const {
    const std::filesystem::path log = scratch_ / "gnuplot.log";
    if (!std::filesystem::exists(log)) return;
    const std::string text = readText(log);
    EXPECT_EQ(text.find("rror"), std::string::npos) << text;
    EXPECT_EQ(text.find("arning"), std::string::npos) << text;
  }

  bondline::testing::ScratchDirectory scratch_;
  std::vector<std::string> vehicle_ids_;
};

TEST_F(PlotWriterTest, GivenTheFlightPlotsThenTheScriptReadsEachVehiclesTelemetryByColumnsItHas) {
  writeTelemetry();
  ScenarioParameters scenario;
  scenario.name = "plot-test";
  scenario.world.bridge.resize(2);  // two outlines in each of the two views
  const std::vector<std::string> written = writeFlightPlots(scratch_.string(), scenario, vehicle_ids_);
  ASSERT_TRUE(contains(written, "trajectory.gp"));
  const std::string script = readText(scratch_ / "trajectory.gp");
  EXPECT_NE(script.find("set output 'trajectory.png'"), std::string::npos);
  EXPECT_NE(script.find("plot-test: trajectories"), std::string::npos);
  for (const std::string& id : vehicle_ids_) {
    EXPECT_NE(script.find("'telemetry_" + id + ".csv'"), std::string::npos) << id;
  }
  // Objects 1-2 in the top view, 3-4 in the side view.
  EXPECT_NE(script.find("set object 4 rect"), std::string::npos);
  EXPECT_EQ(script.find("set object 5 rect"), std::string::npos);
  const std::set<std::string> header = headerOf(scratch_ / "telemetry_manipulator.csv");
  const std::set<std::string> named = columnsNamedIn(script);
  EXPECT_GE(named.size(), 8u);  // t, tracking, x, y, z, ref_x, ref_y, ref_z
  for (const std::string& column : named) EXPECT_TRUE(header.count(column)) << "no telemetry column " << column;
  EXPECT_EQ(contains(written, "trajectory.png"), gnuplotAvailable());
  if (gnuplotAvailable()) {
    EXPECT_TRUE(isPng(scratch_ / "trajectory.png"));
    expectNoGnuplotComplaint();
  }
}

TEST_F(PlotWriterTest, GivenTheForcePlotThenItReadsTheContactColumnsAndMarksTheContactInstant) {
  writeTelemetry();
  const std::vector<std::string> written = writeForcePlot(scratch_.string(), "wall", "manipulator", 0.125);
  ASSERT_TRUE(contains(written, "force_manipulator.gp"));
  const std::string script = readText(scratch_ / "force_manipulator.gp");
  EXPECT_NE(script.find("set arrow from 0.125, graph 0 to 0.125, graph 1"), std::string::npos);
  const std::set<std::string> header = headerOf(scratch_ / "telemetry_manipulator.csv");
  const std::set<std::string> named = columnsNamedIn(script);
  for (const char* column : {"f_true_x", "f_meas_y", "f_ref_z"}) EXPECT_TRUE(named.count(column)) << column;
  for (const std::string& column : named) EXPECT_TRUE(header.count(column)) << "no telemetry column " << column;
  EXPECT_EQ(contains(written, "force_manipulator.png"), gnuplotAvailable());
  if (gnuplotAvailable()) {
    EXPECT_TRUE(isPng(scratch_ / "force_manipulator.png"));
    expectNoGnuplotComplaint();
  }
  // No contact: no marker.
  writeForcePlot(scratch_.string(), "wall", "manipulator", std::nullopt);
  EXPECT_EQ(readText(scratch_ / "force_manipulator.gp").find("set arrow"), std::string::npos);
}

TEST_F(PlotWriterTest, GivenTheCurePlotThenTimeIsCountedFromTheCureAndTheReferenceDrawnAtItsForce) {
  writeTelemetry();
  const std::vector<std::string> written = writeCurePlot(scratch_.string(), "m-1", "manipulator", 42.5, 5.0);
  ASSERT_TRUE(contains(written, "cure_m-1.gp"));
  const std::string script = readText(scratch_ / "cure_m-1.gp");
  EXPECT_NE(script.find("(column('t')-42.5)"), std::string::npos);
  EXPECT_NE(script.find(", 5 with lines dt 2 lw 2 title 'reference'"), std::string::npos);
  const std::set<std::string> header = headerOf(scratch_ / "telemetry_manipulator.csv");
  for (const std::string& column : columnsNamedIn(script)) EXPECT_TRUE(header.count(column)) << column;
}

TEST_F(PlotWriterTest, GivenSweepSeriesThenOneLinePerRunAndTheFirstRunsReferenceAndNothingBelowOneRun) {
  EXPECT_TRUE(writeSweepForcePlot(scratch_.string(), "sweep", {"a.csv", "1.0"}).empty());
  EXPECT_FALSE(std::filesystem::exists(scratch_ / "sweep_force.gp"));
  const std::vector<std::string> written =
      writeSweepForcePlot(scratch_.string(), "sweep", {"run_1/telemetry.csv", "2.5", "soft", "run_2/telemetry.csv", "3", "hard"});
  ASSERT_TRUE(contains(written, "sweep_force.gp"));
  const std::string script = readText(scratch_ / "sweep_force.gp");
  EXPECT_NE(script.find("'run_1/telemetry.csv' using (column('t') - 2.5)"), std::string::npos);
  EXPECT_NE(script.find("'run_2/telemetry.csv' using (column('t') - 3)"), std::string::npos);
  EXPECT_NE(script.find("title 'soft'"), std::string::npos);
  EXPECT_NE(script.find("title 'hard'"), std::string::npos);
  // The reference is drawn once, from the first run.
  const std::size_t reference = script.find("column('f_ref_x')");
  ASSERT_NE(reference, std::string::npos);
  EXPECT_EQ(script.find("column('f_ref_x')", reference + 1), std::string::npos);
}

TEST_F(PlotWriterTest, GivenStiffnessPointsThenTheCsvHasOneRowEachWithOpenIntervalsDrawnToTheTop) {
  const std::vector<StiffnessPoint> points{
      {100.0, 98.0, 101.0, 95.0, 107.0, true},
      {1e5, 9e4, 0.0, 2e4, std::numeric_limits<double>::infinity(), false},
  };
  const std::vector<std::string> written = writeSweepStiffnessPlot(scratch_.string(), "stiffness", points);
  ASSERT_TRUE(contains(written, "sweep_stiffness.csv"));
  ASSERT_TRUE(contains(written, "sweep_stiffness.gp"));
  const std::vector<std::string> lines = readLines(scratch_ / "sweep_stiffness.csv");
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[0], "true_n_per_m,effective_n_per_m,estimate_n_per_m,lower_n_per_m,upper_n_per_m,resolved");
  EXPECT_EQ(lines[1], "100,98,101,95,107,1");
  // Open above: drawn to ten times the highest stiffness (1e5), the plot's top.
  EXPECT_EQ(lines[2], "100000,90000,0,20000,1e+06,0");
  const std::string script = readText(scratch_ / "sweep_stiffness.gp");
  // The y range runs from half the lowest value (95 / 2) to the top.
  EXPECT_NE(script.find("set yrange [47.5:1e+06]"), std::string::npos) << script;
  EXPECT_EQ(contains(written, "sweep_stiffness.png"), gnuplotAvailable());
  if (gnuplotAvailable()) {
    EXPECT_TRUE(isPng(scratch_ / "sweep_stiffness.png"));
    expectNoGnuplotComplaint();
  }
  EXPECT_TRUE(writeSweepStiffnessPlot(scratch_.string(), "none", {}).empty());
}

}  // namespace
}  // namespace bondline::runner
