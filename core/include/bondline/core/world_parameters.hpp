#pragma once
// The static world: ground, bridge elements, wind. Contact stiffness and damping
// are properties of the world, read by the simulation only; no controller sees them.
#include <string>
#include <vector>

#include "bondline/core/frames.hpp"

namespace bondline {

struct SurfaceMaterial {
  double stiffness = 1e5;   // N/m
  double damping = 1e3;     // N s/m
  double friction = 0.8;    // Coulomb coefficient
  Vector3 color{0.6, 0.6, 0.6};  // linear RGB in [0, 1], for rendering
};

// A box of concrete or steel. Its faces are the surfaces a vehicle may touch.
struct BridgeElement {
  std::string name;
  Vector3 center = Vector3::Zero();  // m, world
  Vector3 size{1.0, 1.0, 1.0};       // m, full extents along the box axes
  Quaternion orientation = Quaternion::Identity();
  SurfaceMaterial material;
};

struct WindParameters {
  Vector3 steady = Vector3::Zero();  // m/s, world
  double gust_standard_deviation = 0.0;  // m/s per axis
  double gust_time_constant = 2.0;       // s, correlation time of the gusts
};

// When sprayed resin and the hardener-coated sensor make a bond (the
// two-component adhesive): the sensor's contact face must overlap the paint,
// contact must start within the resin's worklife after it was sprayed, and the
// force must stay inside a window for the cure time; short interruptions are
// forgiven up to a total. Properties of the resin, read by the simulation only.
struct BondParameters {
  double required_overlap = 0.5;     // fraction of the contact face over a bondable film
  // The thinnest film that bonds: thinner cells are overspray (one droplet on a
  // 2 mm cell is 43 um), which neither fills the gap under the sensor nor
  // counts toward its overlap.
  double minimum_film_m = 1e-4;      // m
  double worklife_s = 600.0;         // s from the first deposit under the face to contact
  double cure_s = 300.0;             // s of force inside the window
  double force_min_n = 1.0;          // N along the face normal
  double force_max_n = 25.0;         // N
  double max_interruption_s = 10.0;  // s in total out of contact or out of the window
};

struct WorldParameters {
  double step_s = 0.001;
  double gravity = 9.80665;  // m/s^2
  SurfaceMaterial ground{2e5, 2e3, 1.0, Vector3(0.35, 0.45, 0.30)};
  std::vector<BridgeElement> bridge;
  WindParameters wind;
  BondParameters bond;
};

// The reference bridge: a pier wall facing -x, the deck above, and a girder
// whose lower face is inclined so that its outward normal points 68 degrees below
// the horizontal (approached perpendicularly at delta = 68 degrees).
std::vector<BridgeElement> defaultBridge();

}  // namespace bondline
