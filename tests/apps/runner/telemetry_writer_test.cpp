// The per-vehicle telemetry CSV (apps/runner/src/telemetry_writer.hpp): its
// columns for each kind of vehicle, one row per write, and every value where
// its column says, against a skill agent on the mock hardware and a truth
// whose every field is set to a value of its own.
#include "telemetry_writer.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "agents/skills/skill_test_rig.hpp"
#include "support/scratch_directory.hpp"

namespace bondline::runner {
namespace {

using bondline::testing::SkillRig;
using bondline::testing::RigOptions;

std::vector<std::string> splitCsv(const std::string& line) {
  std::vector<std::string> fields;
  std::stringstream stream(line);
  std::string field;
  while (std::getline(stream, field, ',')) fields.push_back(field);
  if (!line.empty() && line.back() == ',') fields.emplace_back();
  return fields;
}

struct Csv {
  std::vector<std::string> header;
  std::vector<std::map<std::string, std::string>> rows;  // by column name
  std::vector<std::size_t> row_widths;
};

Csv readCsv(const std::string& path) {
  std::ifstream file(path);
  Csv csv;
  std::string line;
  if (!std::getline(file, line)) return csv;
  csv.header = splitCsv(line);
  while (std::getline(file, line)) {
    const std::vector<std::string> fields = splitCsv(line);
    csv.row_widths.push_back(fields.size());
    std::map<std::string, std::string> row;
    for (std::size_t i = 0; i < fields.size() && i < csv.header.size(); ++i) row[csv.header[i]] = fields[i];
    csv.rows.push_back(row);
  }
  return csv;
}

double number(const std::map<std::string, std::string>& row, const std::string& column) {
  const auto found = row.find(column);
  if (found == row.end()) {
    ADD_FAILURE() << "no column " << column;
    return 0.0;
  }
  return std::stod(found->second);
}

// A truth with a distinct value in every field the telemetry reads.
sim::VehicleTruth truthFor(const VehicleParameters& vehicle, int row) {
  sim::VehicleTruth truth;
  truth.pose.position = Vector3(1.5, 2.5, 3.5 + row);
  truth.pose.orientation = quaternionFromEuler(0.1, -0.2, 0.3);
  truth.linear_velocity = Vector3(0.3, 0.4, 0.0);  // speed 0.5
  for (std::size_t i = 0; i < vehicle.airframe.rotors.size(); ++i) truth.rotor_speeds.push_back(100.0 * (i + 1));
  truth.battery.state_of_charge = 0.8;
  truth.battery.remaining_flight_time_s = 600.0;
  truth.energy_used_j = 1234.5;
  truth.collisions = 2;
  truth.joint_positions = Vector3(0.1, 0.2, 0.3);
  truth.force_torque.force_tool = Vector3(1.0, 2.0, 3.0);
  truth.force_torque.force_world = Vector3(4.0, 5.0, 6.0);
  truth.tool_in_contact = true;
  truth.contact_face.position = Vector3(0.7, 0.8, 0.9);
  if (vehicle.arm) truth.sensor = vehicle.arm->sensor;
  truth.spraying = true;
  return truth;
}

std::vector<std::string> flightColumns(std::size_t rotors) {
  std::vector<std::string> columns{"t",  "phase", "tracking", "x",   "y",  "z",  "ref_x", "ref_y",   "ref_z",
                                   "roll", "pitch", "yaw",    "ref_yaw", "vx", "vy", "vz",  "speed", "thrust_n"};
  for (std::size_t i = 0; i < rotors; ++i) columns.push_back("rotor" + std::to_string(i));
  for (const char* column : {"battery_soc", "remaining_flight_time_s", "energy_j", "collisions"}) columns.push_back(column);
  return columns;
}

class TelemetryWriterTest : public ::testing::Test {
 protected:
  // The agent hovering where it starts, so its stack has a setpoint and a thrust.
  static void hover(SkillRig& rig) {
    rig.submit(bondline::testing::goalOf(SkillKind::hover));
    rig.run(0.2);
  }
  bondline::testing::ScratchDirectory scratch_;
};

TEST_F(TelemetryWriterTest, GivenAManipulatorThenTheFlightArmAndContactColumnsInOrderAndOneRowPerWrite) {
  SkillRig rig;
  hover(rig);
  const VehicleParameters& vehicle = rig.setup.vehicle;
  const std::string path = scratch_.path("telemetry_manipulator.csv");
  {
    TelemetryWriter writer(path, vehicle, 9.81);
    ASSERT_TRUE(writer.ok());
    for (int row = 0; row < 3; ++row) writer.write(10.0 + 0.25 * row, "pressing", rig.agent, truthFor(vehicle, row));
  }
  const Csv csv = readCsv(path);
  std::vector<std::string> expected = flightColumns(vehicle.airframe.rotors.size());
  for (const char* column :
       {"q1", "q2", "q3", "ft_fx", "ft_fy", "ft_fz", "ft_world_fx", "ft_world_fy", "ft_world_fz", "f_ref_x", "f_ref_y",
        "f_ref_z", "f_meas_x", "f_meas_y", "f_meas_z", "f_true_x", "f_true_y", "f_true_z", "kappa_normal",
        "kappa_tangent1", "kappa_tangent2", "in_contact", "tool_touching", "face_x", "face_y", "face_z"}) {
    expected.push_back(column);
  }
  EXPECT_EQ(csv.header, expected);
  ASSERT_EQ(csv.rows.size(), 3u);
  for (const std::size_t width : csv.row_widths) EXPECT_EQ(width, expected.size());

  const auto& row = csv.rows[1];
  EXPECT_EQ(row.at("t"), "10.250");
  EXPECT_EQ(row.at("phase"), "pressing");
  EXPECT_EQ(row.at("tracking"), rig.agent.lastTick().command.tracking ? "1" : "0");
  EXPECT_EQ(row.at("x"), "1.50000");
  EXPECT_EQ(row.at("z"), "4.50000");  // the second row's own truth
  const Vector3& reference = rig.agent.lastTick().command.setpoint.translation.position;
  EXPECT_NEAR(number(row, "ref_x"), reference.x(), 5e-6);
  EXPECT_NEAR(number(row, "ref_z"), reference.z(), 5e-6);
  EXPECT_NEAR(number(row, "roll"), 0.1, 1e-5);
  EXPECT_NEAR(number(row, "pitch"), -0.2, 1e-5);
  EXPECT_NEAR(number(row, "yaw"), 0.3, 1e-5);
  EXPECT_EQ(row.at("speed"), "0.5000");
  EXPECT_NEAR(number(row, "thrust_n"), rig.agent.controlStack().thrustAttitude().thrust, 5e-4);
  EXPECT_GT(number(row, "thrust_n"), 0.0);
  EXPECT_EQ(row.at("rotor0"), "100.0");
  EXPECT_EQ(row.at("rotor3"), "400.0");
  EXPECT_EQ(row.at("battery_soc"), "0.80000");
  EXPECT_EQ(row.at("remaining_flight_time_s"), "600.0");
  EXPECT_EQ(row.at("energy_j"), "1234.5");
  EXPECT_EQ(row.at("collisions"), "2");
  EXPECT_EQ(row.at("q2"), "0.20000");
  EXPECT_EQ(row.at("ft_fz"), "3.0000");
  EXPECT_EQ(row.at("ft_world_fx"), "4.0000");
  // Without a contact session: no reference, no filtered force, no kappa, not in contact.
  EXPECT_EQ(row.at("f_ref_x"), "0.0000");
  EXPECT_EQ(row.at("f_meas_z"), "0.0000");
  EXPECT_EQ(row.at("kappa_normal"), "0");
  EXPECT_EQ(row.at("in_contact"), "0");
  EXPECT_EQ(row.at("tool_touching"), "1");
  // The true pressing force: the world force less the rod's and sensor's weight.
  const double tool_weight = (vehicle.arm->tool_mass + vehicle.arm->sensor.mass_kg) * 9.81;
  EXPECT_NEAR(number(row, "f_true_x"), 4.0, 5e-5);
  EXPECT_NEAR(number(row, "f_true_z"), 6.0 - tool_weight, 5e-5);
  EXPECT_EQ(row.at("face_y"), "0.80000");
}

TEST_F(TelemetryWriterTest, GivenTheSensorReleasedThenThePressingForceNoLongerTakesOffItsWeight) {
  SkillRig rig;
  hover(rig);
  const VehicleParameters& vehicle = rig.setup.vehicle;
  const std::string path = scratch_.path("telemetry.csv");
  {
    TelemetryWriter writer(path, vehicle, 9.81);
    sim::VehicleTruth truth = truthFor(vehicle, 0);
    truth.payload_released = true;
    writer.write(1.0, "detach", rig.agent, truth);
  }
  const Csv csv = readCsv(path);
  ASSERT_EQ(csv.rows.size(), 1u);
  EXPECT_NEAR(number(csv.rows[0], "f_true_z"), 6.0 - vehicle.arm->tool_mass * 9.81, 5e-5);
}

TEST_F(TelemetryWriterTest, GivenASprayerThenNoArmColumnsAndTheNozzleLast) {
  RigOptions options;
  options.type = VehicleType::sprayer;
  SkillRig rig(options);
  hover(rig);
  const VehicleParameters& vehicle = rig.setup.vehicle;
  const std::string path = scratch_.path("telemetry_sprayer.csv");
  {
    TelemetryWriter writer(path, vehicle, 9.81);
    writer.write(2.0, "spray", rig.agent, truthFor(vehicle, 0));
    sim::VehicleTruth closed = truthFor(vehicle, 1);
    closed.spraying = false;
    writer.write(2.001, "spray", rig.agent, closed);
  }
  const Csv csv = readCsv(path);
  std::vector<std::string> expected = flightColumns(vehicle.airframe.rotors.size());
  expected.push_back("spraying");
  EXPECT_EQ(csv.header, expected);
  ASSERT_EQ(csv.rows.size(), 2u);
  EXPECT_EQ(csv.rows[0].at("spraying"), "1");
  EXPECT_EQ(csv.rows[1].at("spraying"), "0");
  EXPECT_EQ(csv.rows[1].at("t"), "2.001");
}

TEST_F(TelemetryWriterTest, GivenAPathThatCannotBeOpenedThenNotOkAndWritingDoesNothing) {
  SkillRig rig;
  const std::string path = scratch_.path("missing-directory/telemetry.csv");
  TelemetryWriter writer(path, rig.setup.vehicle, 9.81);
  EXPECT_FALSE(writer.ok());
  writer.write(0.0, "idle", rig.agent, truthFor(rig.setup.vehicle, 0));
  EXPECT_FALSE(std::filesystem::exists(path));
}

}  // namespace
}  // namespace bondline::runner
