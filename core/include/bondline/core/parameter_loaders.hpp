#pragma once
// The section readers of core's parameters and the number rules every loader
// declares its values with. Include it from loader .cpp files only: it brings
// in yaml-cpp (parameter_reader.hpp).
#include "bondline/core/parameter_reader.hpp"
#include "bondline/core/sensor_catalog.hpp"
#include "bondline/core/vehicle_parameters.hpp"
#include "bondline/core/world_parameters.hpp"

namespace bondline::loaders {

// `sensors`: the catalog a manipulator's `arm.sensor` names its first sensor from.
VehicleParameters readVehicle(ParameterReader& reader, const std::string& id, const SensorCatalog& sensors);
// The top-level `sensors:` section: user entries keyed by name, each checked
// (validateSensor); the catalog is the embedded entries with these added.
SensorCatalog readSensorCatalog(ParameterReader& root);
WorldParameters readWorld(ParameterReader reader);
CameraParameters readCamera(ParameterReader reader);
SurfaceMaterial readMaterial(ParameterReader& reader, const SurfaceMaterial& defaults);
// Orientation from `rpy_deg: [roll, pitch, yaw]` in degrees.
Quaternion readOrientation(ParameterReader& reader, std::string_view key, std::string_view description);

inline NumberRule positive(std::string_view unit, double default_value, std::string_view description) {
  return NumberRule{unit, default_value, 0.0, {}, {}, {}, description};
}
inline NumberRule nonNegative(std::string_view unit, double default_value, std::string_view description) {
  return NumberRule{unit, default_value, {}, 0.0, {}, {}, description};
}
inline NumberRule between(std::string_view unit, double default_value, double low, double high,
                          std::string_view description) {
  return NumberRule{unit, default_value, {}, low, high, {}, description};
}
inline NumberRule anyNumber(std::string_view unit, double default_value, std::string_view description) {
  return NumberRule{unit, default_value, {}, {}, {}, {}, description};
}

}  // namespace bondline::loaders
