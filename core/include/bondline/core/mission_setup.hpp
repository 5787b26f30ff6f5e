#pragma once
// A sensor-mount mission as a scenario file states it (`missions:` keyed by
// id). The loader checks types, presence and that the vehicles exist with the
// right roles; the mission layer (behaviors/mission_spec.hpp) checks the
// ranges, so a file and an HTTP request are held to the same rules.
#include <optional>
#include <string>

#include "bondline/core/frames.hpp"

namespace bondline {

struct MissionSetup {
  std::string id;
  Vector3 target = Vector3::Zero();    // m, world: where the resin and the sensor go
  Vector3 normal = -Vector3::UnitX();  // outward surface normal
  double force_n = 5.0;                // N
  double cure_s = 300.0;               // s the force is held
  double worklife_s = 600.0;           // s: contact must begin within this after spraying
  std::string sensor = "accelerometer";
  double spray_duration_s = 4.0;       // s
  std::string sprayer;                 // vehicle ids
  std::string manipulator;
  double submit_at_s = 0.0;            // s of simulation time when the mission is submitted
  std::optional<double> spray_standoff_m;
  std::optional<double> detect_standoff_m;
  std::optional<double> approach_speed_mps;
};

}  // namespace bondline
