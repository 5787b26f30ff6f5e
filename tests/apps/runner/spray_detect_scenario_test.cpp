// The spray_detect scenario end to end in the ODE world: the sprayer paints a
// blob on the pier wall, the manipulator surveys it at 1.3-1.7 m while moving
// and its agent's blob perception locks on; the report's detection is checked
// against the goals of issue 5 (1 cm, 1 degree) and its files are read back.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "bondline/image_io/png_file.hpp"
#include "bondline/runner/scenario_run.hpp"
#include "support/scratch_directory.hpp"

namespace bondline::runner {
namespace {

// This process's scratch directory (removed at exit).
std::string runDirectory() {
  static const testing::ScratchDirectory directory;
  return directory.string();
}

void expectTheGoals(const RunReport& report) {
  ASSERT_EQ(report.outcome, "completed") << report.reason;
  ASSERT_TRUE(report.detection.has_value());
  const DetectionReport& detection = *report.detection;
  EXPECT_EQ(detection.vehicle_id, "manipulator");
  EXPECT_TRUE(detection.locked);
  // The pass streams ~4 s at 30 Hz.
  EXPECT_GT(detection.frames, 90);
  EXPECT_GE(detection.detected_frames, 0.9 * detection.frames);
  EXPECT_GT(detection.locked_frames, 0.8 * detection.frames);
  // Issue 5's goals are 1 cm and 1 deg. Measured on the default seed 1.14 mm
  // and 0.085 deg; over seeds 1-10 1.13-1.33 mm and 0.064-0.162 deg
  // (`bench/studies/scenario_seeds.py --seeds 10 --scenarios spray_detect`,
  // issue 18): 2 mm and 0.3 deg, 1.5x and 1.9x the worst seed.
  ASSERT_TRUE(detection.rmse_m.has_value());
  EXPECT_LE(*detection.rmse_m, 2e-3);
  ASSERT_TRUE(detection.normal_error_deg.has_value());
  EXPECT_LE(*detection.normal_error_deg, 0.3);
  // The resin landed on the pier wall in front of the nozzle, and the last
  // estimate is where it landed.
  ASSERT_TRUE(detection.truth_m.has_value());
  EXPECT_NEAR(detection.truth_m->x(), 6.0, 1e-6);
  EXPECT_NEAR(detection.truth_m->y(), 0.0, 0.05);
  EXPECT_NEAR(detection.truth_m->z(), 3.0, 0.1);
  ASSERT_TRUE(detection.estimate_m.has_value());
  EXPECT_LT((*detection.estimate_m - *detection.truth_m).norm(), 2.5e-3) << "1.11 mm measured";
  EXPECT_GT(detection.time_per_frame_ms, 0.0);
  for (const VehicleReport& vehicle : report.vehicles) {
    EXPECT_EQ(vehicle.collisions, 0) << vehicle.id;
    EXPECT_EQ(vehicle.final_phase, "landed") << vehicle.id;
  }
}

void expectTheContractsKeys(const RunReport& report) {
  const nlohmann::json json = nlohmann::json::parse(toJson(report));
  ASSERT_TRUE(json.contains("detection"));
  const nlohmann::json& detection = json["detection"];
  std::vector<std::string> keys;
  for (const auto& [key, value] : detection.items()) keys.push_back(key);
  std::sort(keys.begin(), keys.end());
  EXPECT_EQ(keys, (std::vector<std::string>{"blob_center_estimate_m", "blob_center_truth_m", "detected_frames",
                                            "frames", "normal_error_deg", "rmse_m", "time_per_frame_ms"}));
  EXPECT_TRUE(detection["frames"].is_number_integer());
  EXPECT_TRUE(detection["detected_frames"].is_number_integer());
  EXPECT_EQ(detection["blob_center_truth_m"].size(), 3u);
  EXPECT_EQ(detection["blob_center_estimate_m"].size(), 3u);
  EXPECT_DOUBLE_EQ(detection["rmse_m"].get<double>(), *report.detection->rmse_m);
}

void expectTheFiles(const RunReport& report) {
  const std::vector<std::string>& files = report.files;
  ASSERT_NE(std::find(files.begin(), files.end(), "detection_manipulator.csv"), files.end());
  ASSERT_NE(std::find(files.begin(), files.end(), "detection_frame_manipulator.png"), files.end());
  const Result<ColorImage, image_io::ImageIoCode> frame =
      image_io::readColorPng(runDirectory() + "/detection_frame_manipulator.png");
  ASSERT_TRUE(frame.ok()) << frame.message();
  EXPECT_EQ(frame.value().width, 640);
  EXPECT_EQ(frame.value().height, 480);
  int green = 0;
  int orange = 0;
  for (std::size_t i = 0; i + 2 < frame.value().rgb.size(); i += 3) {
    const std::uint8_t* p = &frame.value().rgb[i];
    if (p[0] == 0 && p[1] == 255 && p[2] == 0) ++green;  // the drawn circle and cross
    if (p[0] > 180 && p[1] < 140 && p[2] < 60) ++orange;   // the resin
  }
  EXPECT_GT(green, 100);
  EXPECT_GT(orange, 300);
  std::ifstream csv(runDirectory() + "/detection_manipulator.csv");
  std::string line;
  int rows = -1;  // the header
  while (std::getline(csv, line)) ++rows;
  EXPECT_EQ(rows, report.detection->frames);
}

// One run (3 s of wall time) checked three ways.
TEST(SprayDetectScenarioTest, GivenTheSurveyPassThenTheGoalsHoldAndTheReportAndFilesAreComplete) {
  const ScenarioParameters scenario =
      loadScenarioFile(std::string(BONDLINE_SOURCE_DIR) + "/configs/scenarios/spray_detect.yaml");
  RunOptions options;
  options.output_directory = runDirectory();
  options.write_plots = false;  // gnuplot is not what is tested here
  const RunReport report = runScenario(scenario, options);
  ASSERT_TRUE(report.detection.has_value()) << report.reason;
  ASSERT_TRUE(report.detection->rmse_m.has_value()) << report.reason;
  {
    SCOPED_TRACE("goals");
    expectTheGoals(report);
  }
  {
    SCOPED_TRACE("report keys");
    expectTheContractsKeys(report);
  }
  {
    SCOPED_TRACE("files");
    expectTheFiles(report);
  }
}

}  // namespace
}  // namespace bondline::runner
