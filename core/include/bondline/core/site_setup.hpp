#pragma once
// A named place on the structure (`sites:` in a scenario file), so that a
// mission request can say "pier-wall" instead of coordinates. The loader checks
// that each name is unique, the normal is a unit vector, and the point lies on
// the surface of a bridge element with the normal pointing out of it.
#include <string>

#include "bondline/core/frames.hpp"

namespace bondline {

struct SiteSetup {
  std::string name;
  Vector3 point = Vector3::Zero();     // m, world: on a bridge element's surface
  Vector3 normal = -Vector3::UnitX();  // outward surface normal, unit
  std::string description;
};

}  // namespace bondline
