#pragma once
// The inspection sensors a manipulator can mount: a mission's `sensor` names
// one. Each is a box with a mass, a centre of mass and the face that is glued
// to the bridge. The embedded entries (accelerometer, strain_gauge,
// tilt_meter) can be replaced and added to by a scenario's `sensors:` section;
// every entry is validated once, when it is read.
//
// The sensor frame (REP-103, as the sensor's own drawing shows it standing on
// its base): origin at the centre of the housing box, x forward, y left, z up;
// `size_m` is the box's extent along x, y and z, `centre_of_mass_m` is in this
// frame, and `contact_face` names the glued face by its outward axis ("-z":
// the base, the default).
//
// Mounted on the rod, the glued face looks along the tool's +x (the rod's
// axis, towards the surface) with its centre on that axis, and the rod holds
// the centre of the opposite face. About the axis, the face's first in-plane
// axis taken cyclically after its own (x -> y -> z -> x) lies along the tool's
// +y: for "-z", sensor x is tool y and sensor -y is tool z.
#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "bondline/core/field_issue.hpp"
#include "bondline/core/frames.hpp"

namespace bondline {

enum class SensorFace { plus_x, minus_x, plus_y, minus_y, plus_z, minus_z };

// "+x", "-x", ..., "-z".
const char* sensorFaceName(SensorFace face);
std::optional<SensorFace> sensorFaceFromName(std::string_view name);

// The declared envelope of a sensor entry (validateSensor enforces it).
inline constexpr double kMaxSensorMassKg = 0.25;   // what the arm, the press and the study cover
inline constexpr double kMinSensorExtentM = 0.002;  // m, any side of the housing
inline constexpr double kMaxSensorExtentM = 0.15;   // m: the paint blob is ~0.1 m across

struct SensorPayload {
  std::string name = "accelerometer";
  double mass_kg = 0.05;
  Vector3 size_m{0.04, 0.04, 0.02};                  // housing extents along the sensor's x, y, z
  Vector3 centre_of_mass_m = Vector3::Zero();        // sensor frame (origin: the housing's centre)
  SensorFace contact_face = SensorFace::minus_z;     // the glued face
  std::string description;

  // Rotation taking sensor-frame vectors into the tool frame when mounted.
  Matrix3 sensorToTool() const;
  // The housing's depth along the tool axis (from the held face to the glued one).
  double thickness() const;
  // The glued face's extents along the tool's y and z: the bond's footprint.
  double faceWidthY() const;
  double faceWidthZ() const;
  double faceArea() const { return faceWidthY() * faceWidthZ(); }
  // In the tool frame, from the glued face's centre: the housing's centre and
  // the centre of mass (both have x < 0: behind the face, on the rod's side).
  Vector3 boxCentreFromFace() const;
  Vector3 centreOfMassFromFace() const;
  // The housing's extents in the tool frame (x: thickness).
  Vector3 sizeInTool() const;
  // Principal moments of the housing as a uniform box of the sensor's mass,
  // about its centre of mass, in the tool frame (kg m^2; zero for no mass).
  Vector3 inertiaInTool() const;
};

// Every broken rule of an entry, fields named as in the YAML ("mass_kg", ...).
[[nodiscard]] std::vector<FieldIssue> validateSensor(const SensorPayload& sensor);

class SensorCatalog {
 public:
  // The embedded entries only.
  SensorCatalog();
  // The embedded entries with `entries` added; an entry with an embedded
  // entry's name replaces it. Entries are assumed valid (validateSensor).
  explicit SensorCatalog(const std::vector<SensorPayload>& entries);

  const SensorPayload* find(std::string_view name) const;
  const std::vector<SensorPayload>& sensors() const { return sensors_; }
  // "accelerometer, strain_gauge, tilt_meter".
  std::string names() const;
  // Every bad entry (validateSensor), as "sensors.<name>.<field>".
  [[nodiscard]] std::vector<FieldIssue> validate() const;

  static const std::vector<SensorPayload>& embedded();

 private:
  std::vector<SensorPayload> sensors_;
};

}  // namespace bondline
