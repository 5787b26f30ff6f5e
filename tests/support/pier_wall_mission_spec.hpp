#pragma once
// The one mission the core and behaviors tests start from: the pier wall of
// the reference bridge (face at x = 6 m facing -x), a 30 s cure so that a
// whole mission runs in about 90 s of mission time.
#include "bondline/core/mission_spec.hpp"

namespace bondline::testing {

inline MissionSpec pierWallMissionSpec() {
  MissionSpec spec;
  spec.id = "pier-1";
  spec.target = Vector3(6.0, 0.0, 3.0);
  spec.normal = Vector3(-1.0, 0.0, 0.0);
  spec.force_n = 5.0;
  spec.cure_s = 30.0;
  spec.worklife_s = 300.0;
  spec.sensor_type = "accelerometer";
  spec.spray_duration_s = 4.0;
  spec.sprayer_id = "sprayer";
  spec.manipulator_id = "manipulator";
  return spec;
}

}  // namespace bondline::testing
