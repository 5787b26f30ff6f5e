// `bondline plan` as a user runs it: the built executable on files written here.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "support/child_process.hpp"
#include "support/scratch_directory.hpp"
#include <sys/wait.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

namespace {

using ::testing::HasSubstr;

using bondline::testing::CommandResult;
using bondline::testing::runBondline;

// The reference mission's DoFs (docs/REFERENCE_PARAMETERS.md) plus force and beta.
constexpr const char* kHeader = "x,y,z,roll,pitch,yaw,q1,q2,q3,fx,beta";
constexpr const char* kWaypoints =
    "0,0,1,0,0,0,0,0.5,-0.5,0,0.5\n"
    "2,1,2,0,0,0.5,0.2,0.8,-0.8,0,0.5\n"
    "4,1.5,2.5,0,0,0.8,-0.15,0.95,-0.8,0,0.5\n"
    "4.3,1.5,2.5,0,0,0.8,-0.15,0.95,-0.8,5,0.3\n";
constexpr const char* kLimits =
    "0.5,0.5,0.35,1,1,0.5,0.5,0.5,0.5,100,100\n"
    "0.6,0.6,0.4,1,1,0.3,0.5,0.5,0.5,100,100\n";

class PlanCommandTest : public ::testing::Test {
 protected:
  std::string write(const std::string& name, const std::string& text) const {
    const std::string path = (directory_ / name).string();
    std::ofstream(path) << text;
    return path;
  }
  std::string waypoints() const { return write("W.csv", std::string(kHeader) + "\n" + kWaypoints); }
  std::string limits() const { return write("L.csv", std::string(kHeader) + "\n" + kLimits); }

  const bondline::testing::ScratchDirectory directory_;
};

TEST_F(PlanCommandTest, GivenValidFilesThenTheJsonHasTheContractFieldsAndTheCsvItsColumns) {
  const std::string out = (directory_ / "T.csv").string();
  const CommandResult run = runBondline(
      "plan --waypoints " + waypoints() + " --limits " + limits() + " --step-dofs fx,beta --ts 0.01 --out " + out,
      false);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const auto json = nlohmann::json::parse(run.output);
  // 9.6417 s measured (docs/BENCHMARKS.md, "Motion planning": 9.64 s, 966
  // samples); within 0.01 s, about the 0.09 % a doubled grid moves a path like this.
  EXPECT_NEAR(json["duration_s"].get<double>(), 9.6417, 0.01);
  EXPECT_EQ(json["gridpoints"].get<int>(), 100);
  EXPECT_GT(json["solve_time_ms"].get<double>(), 0.0);
  EXPECT_LE(json["max_velocity_ratio"].get<double>(), 1.0 + 1e-3);
  EXPECT_GT(json["max_velocity_ratio"].get<double>(), 0.99) << "time-optimal: some limit is reached";
  EXPECT_LE(json["max_acceleration_ratio"].get<double>(), 1.0 + 1e-3);
  const auto samples = json["samples"].get<std::size_t>();
  EXPECT_EQ(samples, static_cast<std::size_t>(std::ceil(json["duration_s"].get<double>() / 0.01 - 1e-9)) + 1);
  EXPECT_EQ(json["carried_dofs"], nlohmann::json::array({"roll", "pitch"}));

  std::ifstream csv(out);
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header,
            "t,x,y,z,roll,pitch,yaw,q1,q2,q3,fx,beta,"
            "x_d,y_d,z_d,roll_d,pitch_d,yaw_d,q1_d,q2_d,q3_d,fx_d,beta_d,"
            "x_dd,y_dd,z_dd,roll_dd,pitch_dd,yaw_dd,q1_dd,q2_dd,q3_dd,fx_dd,beta_dd");
  std::size_t rows = 0;
  std::string line, last;
  while (std::getline(csv, line)) {
    ++rows;
    last = line;
  }
  EXPECT_EQ(rows, samples);
  std::stringstream fields(last);  // the last sample: the final waypoint, at rest
  std::vector<double> values;
  for (std::string field; std::getline(fields, field, ',');) values.push_back(std::stod(field));
  ASSERT_EQ(values.size(), 34u);
  EXPECT_DOUBLE_EQ(values[1], 4.3);
  EXPECT_DOUBLE_EQ(values[10], 5.0);  // fx stepped to 5 N
  EXPECT_DOUBLE_EQ(values[11], 0.3);  // beta to 0.3
  for (std::size_t j = 12; j < 34; ++j) EXPECT_EQ(values[j], 0.0) << "column " << j;
}

TEST_F(PlanCommandTest, GivenANonNumericCellThenExitTwoNamingFileRowAndColumn) {
  const std::string bad =
      write("W.csv", std::string(kHeader) + "\n0,0,1,0,0,0,0,0.5,-0.5,0,0.5\n2,1,two,0,0,0,0,0,0,0,0.5\n");
  const CommandResult run = runBondline("plan --waypoints " + bad + " --limits " + limits());
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_THAT(run.output, HasSubstr(bad + " row 3, column 3 (z): 'two' is not a number"));
}

TEST_F(PlanCommandTest, GivenAHeaderMismatchThenExitTwoNamingFileRowAndColumn) {
  const std::string bad = write("L.csv", "x,y,z,roll,pitch,psi,q1,q2,q3,fx,beta\n" + std::string(kLimits));
  const CommandResult run = runBondline("plan --waypoints " + waypoints() + " --limits " + bad);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_THAT(run.output, HasSubstr(bad + " row 1, column 6: header 'psi' does not match 'yaw'"));
}

TEST_F(PlanCommandTest, GivenOtherBadInputThenExitTwoAndSaysWhere) {
  const std::string w = waypoints();
  const std::string l = limits();
  struct Case {
    std::string arguments, message;
  };
  const std::string one_row = write("one.csv", std::string(kHeader) + "\n0,0,1,0,0,0,0,0.5,-0.5,0,0.5\n");
  const std::string infinite =
      write("inf.csv", std::string(kHeader) + "\n0,0,1,0,0,0,0,0.5,-0.5,0,0.5\n1,nan,1,0,0,0,0,0,0,0,0.5\n");
  const std::string negative = write("neg.csv", std::string(kHeader) +
                                                    "\n0.5,0.5,0.35,1,1,0.5,0.5,0.5,0.5,100,100\n"
                                                    "0.6,0.6,0.4,1,1,0.3,0,0.5,0.5,100,100\n");
  const std::string three = write("three.csv", std::string(kHeader) + "\n" + kLimits + "1,1,1,1,1,1,1,1,1,1,1\n");
  const std::string short_row = write("short.csv", std::string(kHeader) + "\n0,0,1\n1,1,1,0,0,0,0,0,0,0,0.5\n");
  for (const Case& c : {
           Case{"plan --waypoints /no/such/W.csv --limits " + l, "/no/such/W.csv: cannot open the file"},
           Case{"plan --waypoints " + one_row + " --limits " + l,
                one_row + ": needs at least 2 waypoint rows, found 1"},
           Case{"plan --waypoints " + infinite + " --limits " + l,
                infinite + " row 3, column 2 (y): 'nan' is not finite"},
           Case{"plan --waypoints " + w + " --limits " + negative,
                negative + " row 3, column 7 (q1): acceleration limit must be > 0, got 0"},
           Case{"plan --waypoints " + w + " --limits " + three, three + " row 4: needs exactly 2 rows"},
           Case{"plan --waypoints " + short_row + " --limits " + l, short_row + " row 2, column 4 (roll): 3 values"},
           Case{"plan --waypoints " + w + " --limits " + l + " --step-dofs fx,fq", "--step-dofs: no DoF 'fq' in " + w},
           Case{"plan --waypoints " + w + " --limits " + l + " --step-dofs yaw",
                w + " row 3, column 6 (yaw): step DoF changes before the final waypoint"},
           Case{"plan --waypoints " + w + " --limits " + l + " --ts -1", "--ts: must be > 0"},
           Case{"plan --limits " + l, "--waypoints: required"},
       }) {
    const CommandResult run = runBondline(c.arguments);
    EXPECT_EQ(run.exit_code, 2) << c.arguments << "\n" << run.output;
    EXPECT_THAT(run.output, HasSubstr(c.message)) << c.arguments;
  }
}

TEST_F(PlanCommandTest, GivenHelpThenItExplainsItself) {
  const CommandResult run = runBondline("plan --help");
  EXPECT_EQ(run.exit_code, 0);
  EXPECT_THAT(run.output, HasSubstr("--waypoints"));
  EXPECT_THAT(run.output, HasSubstr("--step-dofs"));
}

}  // namespace

namespace {

// Section 5.3 from the command line: the reference mission's path rehearsed on
// a copy of the embedded contact scenario's manipulator.
TEST_F(PlanCommandTest, GivenModelCorrectThenBothFlightsAreReportedAndTheCorrectedOneIsBetter) {
  const std::string out = (directory_ / "T.csv").string();
  const CommandResult run = runBondline("plan --waypoints " + waypoints() + " --limits " + limits() +
                                            " --step-dofs fx,beta --model-correct --out " + out,
                                        false);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const auto report = nlohmann::json::parse(run.output);
  ASSERT_TRUE(report.contains("model_correction")) << run.output;
  const auto& model = report["model_correction"];
  EXPECT_EQ(model["vehicle"], "manipulator");
  EXPECT_TRUE(model["initial_flight"]["attitude_settled"].get<bool>());
  EXPECT_LT(model["corrected_flight"]["end_effector_rms_orientation_rad"].get<double>(),
            model["initial_flight"]["end_effector_rms_orientation_rad"].get<double>());
  EXPECT_TRUE(std::filesystem::exists(out));
}

TEST_F(PlanCommandTest, GivenModelCorrectWithoutJointDofsThenExit2NamesTheMissingDofs) {
  const std::string header = "x,y,z,yaw";
  const std::string w = write("W2.csv", header + "\n0,0,2,0\n1,0,2,0\n");
  const std::string l = write("L2.csv", header + "\n0.5,0.5,0.35,0.5\n0.6,0.6,0.4,0.3\n");
  const CommandResult run = runBondline("plan --waypoints " + w + " --limits " + l + " --model-correct");
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_THAT(run.output, HasSubstr("q1, q2, q3"));
}

TEST_F(PlanCommandTest, GivenModelCorrectWithAnUnknownVehicleThenExit2NamesTheFlag) {
  const CommandResult run = runBondline("plan --waypoints " + waypoints() + " --limits " + limits() +
                                        " --model-correct --model-vehicle nobody");
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_THAT(run.output, HasSubstr("--model-vehicle"));
}

}  // namespace
