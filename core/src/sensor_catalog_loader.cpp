// The `sensors:` section of a scenario file (core/sensor_catalog.hpp).
#include "bondline/core/parameter_loaders.hpp"
#include "bondline/core/text_rules.hpp"

namespace bondline::loaders {

SensorCatalog readSensorCatalog(ParameterReader& root) {
  std::vector<SensorPayload> entries;
  std::vector<std::string> face_names;
  for (const SensorFace face : {SensorFace::plus_x, SensorFace::minus_x, SensorFace::plus_y, SensorFace::minus_y,
                                SensorFace::plus_z, SensorFace::minus_z}) {
    face_names.emplace_back(sensorFaceName(face));
  }
  auto sensors = root.entries("sensors", false, "name",
                              "sensors a mission's `sensor` may name, besides (or replacing) accelerometer, "
                              "strain_gauge and tilt_meter");
  for (auto& [name, reader] : sensors) {
    SensorPayload sensor;
    sensor.name = name;
    sensor.mass_kg = reader.number("mass_kg", NumberRule{"kg", std::nullopt, {}, 0.0, kMaxSensorMassKg, {},
                                                         "the sensor's mass as mounted (housing, cable, hardener)"});
    sensor.size_m = reader.vector3("size_m",
                                   NumberRule{"m", {}, {}, kMinSensorExtentM, kMaxSensorExtentM, {},
                                              "housing box extents along the sensor's x, y, z (REP-103: x forward, "
                                              "y left, z up, as it stands on its base)"},
                                   std::nullopt);
    sensor.centre_of_mass_m = reader.vector3(
        "centre_of_mass_m",
        NumberRule{"m", {}, {}, -0.5 * kMaxSensorExtentM, 0.5 * kMaxSensorExtentM, {},
                   "centre of mass in the sensor frame (origin: the housing's centre); inside the housing"},
        Vector3::Zero());
    const std::string face = reader.text("contact_face", std::string("-z"), face_names,
                                         "the glued face, by its outward axis in the sensor frame");
    sensor.contact_face = sensorFaceFromName(face).value_or(SensorFace::minus_z);
    sensor.description = reader.text("description", std::string(), {}, "what the sensor is, shown to API clients");
    if (!isIdentifier(name)) reader.fail("", std::string("sensor name '") + name + "' " + kIdentifierRule);
    // Ranges were checked as read; what is left is the cross-field rules.
    for (const FieldIssue& issue : validateSensor(sensor)) {
      if (issue.field == "centre_of_mass_m" || issue.field == "description") reader.fail(issue.field, issue.reason);
    }
    entries.push_back(std::move(sensor));
  }
  return SensorCatalog(entries);
}

}  // namespace bondline::loaders
