#pragma once
// A named place on the structure (`sites:` in a scenario file), so that a
// mission request can say "pier-wall" instead of coordinates. The loader checks
// that each name is unique, the normal is a unit vector, and the point lies on
// the surface of a bridge element with the normal pointing out of it.
#include <string>
#include <vector>

#include "bondline/core/field_issue.hpp"
#include "bondline/core/frames.hpp"

namespace bondline {

struct SiteSetup {
  std::string name;
  Vector3 point = Vector3::Zero();     // m, world: on a bridge element's surface
  Vector3 normal = -Vector3::UnitX();  // outward surface normal, unit
  std::string description;
};

// The sites a mission may name, looked up by name.
class SiteCatalog {
 public:
  SiteCatalog() = default;
  explicit SiteCatalog(std::vector<SiteSetup> sites) : sites_(std::move(sites)) {}
  const SiteSetup* find(const std::string& name) const;
  const std::vector<SiteSetup>& sites() const { return sites_; }
  // "pier-wall, girder-68", or "none configured".
  std::string names() const;
  // Every bad entry of a catalog built in code (name, finite point, unit
  // normal, duplicates), as fields "sites[i]....". A scenario's sites have
  // been checked by the loader already, against the structure too.
  std::vector<FieldIssue> validate() const;

 private:
  std::vector<SiteSetup> sites_;
};

}  // namespace bondline
