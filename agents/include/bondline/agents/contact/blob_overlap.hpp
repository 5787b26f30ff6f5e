#pragma once
// How much of the sensor's glued face lies over the paint blob the mission
// locked, as the agent can tell from its own estimate (pose, joints, arm
// kinematics) and the blob's centre, normal and radius from its camera. The
// truth's bond needs a fraction of the face over the film
// (BondParameters::required_overlap); the agent judges the same fraction
// against its blob, so it neither counts a cure off the resin as curing nor
// lets go of a sensor there.
#include "bondline/core/frames.hpp"

namespace bondline::contact {

struct LockedBlob {
  Vector3 centre = Vector3::Zero();   // m, world
  Vector3 normal = -Vector3::UnitX(); // unit, outward
  double radius_m = 0.0;
};

// The glued face: its centre and the tool frame (x along the approach axis,
// the face spanning the tool's y and z), with its widths along them.
struct GluedFace {
  Pose face;
  double width_y_m = 0.0;
  double width_z_m = 0.0;
};

// The fraction of the face, projected along the blob's normal onto its
// plane, inside the blob's disk, in [0, 1]: sampled on a 20 x 20 grid of
// cell centres (0.25 % a cell). A face or blob of no extent gives 0.
double faceOverlapWithBlob(const GluedFace& face, const LockedBlob& blob);

// The face centre's distance from the blob's centre in the blob's plane (m).
double inPlaneOffset(const Vector3& face_centre, const LockedBlob& blob);

}  // namespace bondline::contact
