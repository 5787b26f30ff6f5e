#pragma once
// The simulation's truth for reports, published by `bondline sim` on a topic
// of its own (bus/: bondline_sensor_truth). Nothing on board and no mission
// logic reads it: only the service's mission results do, so that a
// two-process run is measured as the embedded one is.
#include <cstdint>
#include <optional>
#include <string>

#include "bondline/core/frames.hpp"

namespace bondline {

// One sensor a manipulator released, measured a settling time after the
// release with the definitions of the `bondline run` report
// (runner/mission_measurement.hpp).
struct SensorTruthMessage {
  std::string vehicle_id;           // the manipulator that released it
  std::uint32_t release_index = 0;  // 0: the first sensor this vehicle released in this world
  double time_s = 0.0;              // simulation clock when measured
  std::string sensor;               // catalog name
  bool bond_formed = false;
  std::string bond_reason;          // why it failed (empty when formed)
  Vector3 position = Vector3::Zero();  // m, world: the glued face's centre
  Vector3 axis = Vector3::UnitX();     // unit, world: the sensor's axis into the surface
  int face = -1;                       // the bridge face it is on, -1: none
  std::optional<double> orientation_dot;      // -axis . that face's normal
  std::optional<double> placement_depth_m;    // glued face behind that face's plane
  std::optional<double> placement_error_m;    // in-plane distance to the centroid of its resin
  std::optional<Vector3> paint_centroid;      // resin first deposited since the previous release
};

}  // namespace bondline
