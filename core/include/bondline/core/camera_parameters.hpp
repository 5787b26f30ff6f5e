#pragma once
// Constant parameters of an RGB-D camera (a RealSense D435-like sensor): where
// it sits on the vehicle, its pinhole intrinsics, its rates and noise, and the
// lighting it sees. The simulation renders from these; the perception agent
// reads the intrinsics and the mount from the same numbers.
#include "bondline/core/frames.hpp"
#include "bondline/core/rgbd_image.hpp"

namespace bondline {

// One directional light (the sun) plus ambient light, Lambert shading.
struct LightingParameters {
  Vector3 direction_to_light{-0.6, -0.3, 0.74};  // world, unit after loading: from a surface towards the light
  double diffuse = 0.7;                          // share of the directional light on a surface facing it
  double ambient = 0.4;                          // light reaching every surface
  double level = 1.0;                            // scales both: dusk < 1 < bright
  Vector3 sky_color{0.50, 0.65, 0.85};           // linear RGB in [0, 1], where no surface is hit
};

struct CameraParameters {
  // Mount frame in the body frame: at zero roll, pitch and yaw it looks along
  // body +x. The optical frame (x right, y down, z forward) is fixed to it:
  // optical z = mount x, optical x = -mount y, optical y = -mount z.
  Vector3 mount_position{0.15, 0.0, 0.0};  // m, body frame
  Vector3 mount_rpy = Vector3::Zero();     // rad: roll, pitch, yaw of the mount (Z-Y-X); +pitch looks down
  CameraIntrinsics intrinsics;
  double rate_hz = 30.0;
  // Depth exposes this long after colour (negative: before); each frame carries
  // its own stamp, as a D435's two streams do.
  double depth_time_offset_s = 0.003;
  // Stereo depth noise grows with the square of distance: sigma = this * z^2
  // (baseline 50 mm: about 2 % at 2 m).
  double depth_noise_coefficient = 0.01;  // 1/m
  double min_range = 0.3;                 // m: nearer, the stereo pair cannot match
  double max_range = 10.0;                // m
  // Beyond this angle between the ray and the surface normal the stereo match
  // fails and the depth pixel is a hole.
  double grazing_hole_angle = 1.33;  // rad (about 76 degrees)
  double color_noise = 2.0;          // standard deviation in 8-bit levels per channel (at most 32)
  LightingParameters lighting;

  // The optical frame's pose in the body frame.
  Pose opticalInBody() const;
};

// The fixed rotation from a mount frame (x forward, y left, z up) to the
// optical frame (x right, y down, z forward).
Quaternion mountToOpticalRotation();

}  // namespace bondline
