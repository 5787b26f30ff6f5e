// The sensor catalog: the embedded entries, the sensor frame's mapping onto
// the tool, and the rules every entry is held to.
#include "bondline/core/sensor_catalog.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace bondline {
namespace {

using ::testing::HasSubstr;

bool hasIssue(const std::vector<FieldIssue>& issues, const std::string& field, const std::string& reason_part) {
  for (const FieldIssue& issue : issues) {
    if (issue.field == field && issue.reason.find(reason_part) != std::string::npos) return true;
  }
  return false;
}

TEST(SensorCatalog, GivenNoEntriesThenTheEmbeddedThreeAreThereWithTheirMasses) {
  const SensorCatalog catalog;
  EXPECT_EQ(catalog.names(), "accelerometer, strain_gauge, tilt_meter");
  EXPECT_DOUBLE_EQ(catalog.find("accelerometer")->mass_kg, 0.05);
  EXPECT_DOUBLE_EQ(catalog.find("strain_gauge")->mass_kg, 0.02);
  EXPECT_DOUBLE_EQ(catalog.find("tilt_meter")->mass_kg, 0.12);
  EXPECT_EQ(catalog.find("thermometer"), nullptr);
  EXPECT_TRUE(catalog.validate().empty());
  // The default payload is the embedded accelerometer: the vehicle's figures before the catalog.
  const SensorPayload reference;
  EXPECT_EQ(reference.name, "accelerometer");
  EXPECT_DOUBLE_EQ(reference.thickness(), 0.02);
  EXPECT_DOUBLE_EQ(reference.faceArea(), 0.04 * 0.04);
}

TEST(SensorCatalog, GivenAnEntryWithAnEmbeddedNameThenItReplacesItAndOthersAreAdded) {
  SensorPayload heavier = *SensorCatalog().find("tilt_meter");
  heavier.mass_kg = 0.2;
  SensorPayload logger;
  logger.name = "logger";
  logger.mass_kg = 0.25;
  const SensorCatalog catalog({heavier, logger});
  EXPECT_EQ(catalog.names(), "accelerometer, strain_gauge, tilt_meter, logger");
  EXPECT_DOUBLE_EQ(catalog.find("tilt_meter")->mass_kg, 0.2);
  EXPECT_DOUBLE_EQ(catalog.find("logger")->mass_kg, 0.25);
}

// Glued on its base (-z): the base looks along the tool's +x, sensor x is
// tool y and sensor -y is tool z; the housing lies behind the face.
TEST(SensorCatalog, GivenTheTiltMeterGluedOnItsBaseThenItsFrameMapsOntoTheTool) {
  const SensorPayload& tilt = *SensorCatalog().find("tilt_meter");
  const Matrix3 rotation = tilt.sensorToTool();
  EXPECT_TRUE((rotation * -Vector3::UnitZ()).isApprox(Vector3::UnitX()));
  EXPECT_TRUE((rotation * Vector3::UnitX()).isApprox(Vector3::UnitY()));
  EXPECT_TRUE((rotation * -Vector3::UnitY()).isApprox(Vector3::UnitZ()));
  EXPECT_NEAR(rotation.determinant(), 1.0, 1e-12);
  EXPECT_DOUBLE_EQ(tilt.thickness(), 0.035);
  EXPECT_DOUBLE_EQ(tilt.faceWidthY(), 0.07);
  EXPECT_DOUBLE_EQ(tilt.faceWidthZ(), 0.05);
  EXPECT_TRUE(tilt.sizeInTool().isApprox(Vector3(0.035, 0.07, 0.05)));
  EXPECT_TRUE(tilt.boxCentreFromFace().isApprox(Vector3(-0.0175, 0.0, 0.0)));
  // 4 mm low in the housing is 4 mm nearer the glued base.
  EXPECT_TRUE(tilt.centreOfMassFromFace().isApprox(Vector3(-0.0135, 0.0, 0.0)));
}

TEST(SensorCatalog, GivenEachFaceGluedThenTheToolAxisLooksOutOfThatFace) {
  SensorPayload sensor;
  sensor.size_m = Vector3(0.01, 0.02, 0.03);
  for (const SensorFace face : {SensorFace::plus_x, SensorFace::minus_x, SensorFace::plus_y, SensorFace::minus_y,
                                SensorFace::plus_z, SensorFace::minus_z}) {
    SCOPED_TRACE(sensorFaceName(face));
    sensor.contact_face = face;
    EXPECT_EQ(sensorFaceFromName(sensorFaceName(face)), face);
    const Matrix3 rotation = sensor.sensorToTool();
    EXPECT_TRUE((rotation * rotation.transpose()).isApprox(Matrix3::Identity()));
    EXPECT_NEAR(rotation.determinant(), 1.0, 1e-12);
    const Vector3 extents = (rotation * sensor.size_m.asDiagonal() * rotation.transpose()).diagonal().cwiseAbs();
    EXPECT_TRUE(extents.isApprox(sensor.sizeInTool()));
  }
  EXPECT_FALSE(sensorFaceFromName("bottom"));
}

TEST(SensorCatalog, GivenBrokenEntriesThenEachRuleNamesItsFieldAndWhy) {
  SensorPayload sensor;
  sensor.mass_kg = 0.3;
  EXPECT_TRUE(hasIssue(validateSensor(sensor), "mass_kg", "must be within [0, 0.25] kg")) << joinFieldIssues(validateSensor(sensor));
  sensor.mass_kg = 0.0;
  EXPECT_TRUE(validateSensor(sensor).empty()) << "a massless marker is within the envelope";
  sensor.size_m = Vector3(0.04, 0.2, 0.02);
  EXPECT_TRUE(hasIssue(validateSensor(sensor), "size_m", "within [0.002, 0.15] m, got 0.2 along y"));
  sensor.size_m = Vector3(0.04, 0.04, 0.02);
  sensor.centre_of_mass_m = Vector3(0.0, 0.0, 0.011);
  EXPECT_TRUE(hasIssue(validateSensor(sensor), "centre_of_mass_m", "inside the housing: |z| <= 0.01 m"));
  sensor.centre_of_mass_m = Vector3::Zero();
  sensor.name = "two words";
  EXPECT_TRUE(hasIssue(validateSensor(sensor), "name", "letters, digits"));
  EXPECT_TRUE(hasIssue(SensorCatalog({sensor}).validate(), "sensors.two words.name", "letters, digits"));
}

}  // namespace
}  // namespace bondline
