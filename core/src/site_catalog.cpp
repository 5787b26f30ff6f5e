#include <cmath>
#include <set>

#include "bondline/core/site_setup.hpp"

namespace bondline {

const SiteSetup* SiteCatalog::find(const std::string& name) const {
  for (const SiteSetup& site : sites_) {
    if (site.name == name) return &site;
  }
  return nullptr;
}

std::string SiteCatalog::names() const {
  std::string names;
  for (const SiteSetup& site : sites_) names += (names.empty() ? "" : ", ") + site.name;
  return names.empty() ? "none configured" : names;
}

std::vector<FieldIssue> SiteCatalog::validate() const {
  std::vector<FieldIssue> issues;
  std::set<std::string> names;
  for (std::size_t i = 0; i < sites_.size(); ++i) {
    const SiteSetup& site = sites_[i];
    const std::string field = "sites[" + std::to_string(i) + "]";
    if (site.name.empty() || site.name.size() > 64) issues.push_back({field + ".name", "must be 1 to 64 characters"});
    if (!names.insert(site.name).second) issues.push_back({field + ".name", "'" + site.name + "' is given twice"});
    if (!site.point.allFinite()) issues.push_back({field + ".point", "must be finite"});
    if (!site.normal.allFinite() || std::abs(site.normal.norm() - 1.0) > 1e-3) {
      issues.push_back({field + ".normal", "must be a finite unit vector"});
    }
  }
  return issues;
}

}  // namespace bondline
