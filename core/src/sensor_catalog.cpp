#include "bondline/core/sensor_catalog.hpp"

#include <cmath>
#include <sstream>

#include "bondline/core/text_rules.hpp"

namespace bondline {
namespace {

struct FaceAxes {
  int axis;     // 0, 1, 2: the sensor axis the glued face looks along
  double sign;  // +1 or -1
};

FaceAxes axesOf(SensorFace face) {
  switch (face) {
    case SensorFace::plus_x: return {0, 1.0};
    case SensorFace::minus_x: return {0, -1.0};
    case SensorFace::plus_y: return {1, 1.0};
    case SensorFace::minus_y: return {1, -1.0};
    case SensorFace::plus_z: return {2, 1.0};
    case SensorFace::minus_z: return {2, -1.0};
  }
  return {2, -1.0};
}

std::string number(double value) {
  std::ostringstream text;
  text << value;
  return text.str();
}

// The embedded entries. Figures are typical of the class of instrument, not
// of one product (docs/CONFIGURATION.md, "Sensors", says what each assumes).
std::vector<SensorPayload> embeddedEntries() {
  SensorPayload accelerometer;
  accelerometer.name = "accelerometer";
  accelerometer.mass_kg = 0.05;
  accelerometer.size_m = Vector3(0.04, 0.04, 0.02);
  accelerometer.description = "triaxial MEMS accelerometer in an aluminium housing, glued on its base";
  SensorPayload strain_gauge;
  strain_gauge.name = "strain_gauge";
  strain_gauge.mass_kg = 0.02;
  strain_gauge.size_m = Vector3(0.06, 0.02, 0.006);
  strain_gauge.description = "foil strain gauge on a bonded carrier with its cable clamp, glued on its base";
  SensorPayload tilt_meter;
  tilt_meter.name = "tilt_meter";
  tilt_meter.mass_kg = 0.12;
  tilt_meter.size_m = Vector3(0.07, 0.05, 0.035);
  tilt_meter.centre_of_mass_m = Vector3(0.0, 0.0, -0.004);  // the base plate and electronics sit low
  tilt_meter.description = "biaxial MEMS tilt meter in an aluminium housing, glued on its base";
  return {accelerometer, strain_gauge, tilt_meter};
}

}  // namespace

const char* sensorFaceName(SensorFace face) {
  switch (face) {
    case SensorFace::plus_x: return "+x";
    case SensorFace::minus_x: return "-x";
    case SensorFace::plus_y: return "+y";
    case SensorFace::minus_y: return "-y";
    case SensorFace::plus_z: return "+z";
    case SensorFace::minus_z: return "-z";
  }
  return "-z";
}

std::optional<SensorFace> sensorFaceFromName(std::string_view name) {
  for (const SensorFace face : {SensorFace::plus_x, SensorFace::minus_x, SensorFace::plus_y, SensorFace::minus_y,
                                SensorFace::plus_z, SensorFace::minus_z}) {
    if (name == sensorFaceName(face)) return face;
  }
  return std::nullopt;
}

Matrix3 SensorPayload::sensorToTool() const {
  const FaceAxes face = axesOf(contact_face);
  const Vector3 tool_x = face.sign * Vector3::Unit(face.axis);
  const Vector3 tool_y = Vector3::Unit((face.axis + 1) % 3);
  const Vector3 tool_z = tool_x.cross(tool_y);
  Matrix3 rotation;
  rotation.row(0) = tool_x.transpose();
  rotation.row(1) = tool_y.transpose();
  rotation.row(2) = tool_z.transpose();
  return rotation;
}

double SensorPayload::thickness() const { return size_m[axesOf(contact_face).axis]; }
double SensorPayload::faceWidthY() const { return size_m[(axesOf(contact_face).axis + 1) % 3]; }
double SensorPayload::faceWidthZ() const { return size_m[(axesOf(contact_face).axis + 2) % 3]; }

Vector3 SensorPayload::boxCentreFromFace() const { return Vector3(-0.5 * thickness(), 0.0, 0.0); }

Vector3 SensorPayload::centreOfMassFromFace() const {
  return boxCentreFromFace() + sensorToTool() * centre_of_mass_m;
}

Vector3 SensorPayload::sizeInTool() const { return Vector3(thickness(), faceWidthY(), faceWidthZ()); }

Vector3 SensorPayload::inertiaInTool() const {
  const Vector3 size = sizeInTool();
  const double m = mass_kg / 12.0;
  return Vector3(m * (size.y() * size.y() + size.z() * size.z()), m * (size.x() * size.x() + size.z() * size.z()),
                 m * (size.x() * size.x() + size.y() * size.y()));
}

std::vector<FieldIssue> validateSensor(const SensorPayload& sensor) {
  std::vector<FieldIssue> issues;
  if (!isIdentifier(sensor.name)) issues.push_back({"name", kIdentifierRule});
  if (!std::isfinite(sensor.mass_kg) || sensor.mass_kg < 0.0 || sensor.mass_kg > kMaxSensorMassKg) {
    issues.push_back({"mass_kg", "must be within [0, " + number(kMaxSensorMassKg) +
                                     "] kg (the payload the arm and the press are validated for), got " +
                                     number(sensor.mass_kg)});
  }
  bool size_valid = true;
  for (int axis = 0; axis < 3; ++axis) {
    const double extent = sensor.size_m[axis];
    if (!std::isfinite(extent) || extent < kMinSensorExtentM || extent > kMaxSensorExtentM) {
      issues.push_back({"size_m", std::string("each extent must be within [") + number(kMinSensorExtentM) + ", " +
                                      number(kMaxSensorExtentM) + "] m, got " + number(extent) + " along " +
                                      "xyz"[axis]});
      size_valid = false;
      break;
    }
  }
  if (!sensor.centre_of_mass_m.allFinite()) {
    issues.push_back({"centre_of_mass_m", "must be finite"});
  } else if (size_valid) {
    for (int axis = 0; axis < 3; ++axis) {
      if (std::abs(sensor.centre_of_mass_m[axis]) > 0.5 * sensor.size_m[axis] + 1e-12) {
        issues.push_back({"centre_of_mass_m", std::string("must lie inside the housing: |") + "xyz"[axis] +
                                                  "| <= " + number(0.5 * sensor.size_m[axis]) + " m, got " +
                                                  number(sensor.centre_of_mass_m[axis])});
        break;
      }
    }
  }
  if (!sensor.description.empty()) {
    if (const auto problem = labelProblem(sensor.description, 200)) issues.push_back({"description", *problem});
  }
  return issues;
}

SensorCatalog::SensorCatalog() : sensors_(embedded()) {}

SensorCatalog::SensorCatalog(const std::vector<SensorPayload>& entries) : sensors_(embedded()) {
  for (const SensorPayload& entry : entries) {
    bool replaced = false;
    for (SensorPayload& existing : sensors_) {
      if (existing.name == entry.name) {
        existing = entry;
        replaced = true;
      }
    }
    if (!replaced) sensors_.push_back(entry);
  }
}

const SensorPayload* SensorCatalog::find(std::string_view name) const {
  for (const SensorPayload& sensor : sensors_) {
    if (sensor.name == name) return &sensor;
  }
  return nullptr;
}

std::string SensorCatalog::names() const {
  std::string names;
  for (const SensorPayload& sensor : sensors_) names += (names.empty() ? "" : ", ") + sensor.name;
  return names;
}

std::vector<FieldIssue> SensorCatalog::validate() const {
  std::vector<FieldIssue> issues;
  for (const SensorPayload& sensor : sensors_) {
    for (FieldIssue& issue : prefixFieldIssues(validateSensor(sensor), "sensors." + sensor.name)) {
      issues.push_back(std::move(issue));
    }
  }
  return issues;
}

const std::vector<SensorPayload>& SensorCatalog::embedded() {
  static const std::vector<SensorPayload> entries = embeddedEntries();
  return entries;
}

}  // namespace bondline
