#include "bondline/agents/planning/dof_roles.hpp"

#include <algorithm>
#include <limits>

namespace bondline::planning {

std::vector<DofRole> dofRoles(const std::vector<std::string>& names, const std::vector<std::string>& step_names) {
  std::vector<DofRole> roles;
  for (const std::string& name : names) {
    if (std::find(step_names.begin(), step_names.end(), name) != step_names.end()) {
      roles.push_back(DofRole::step);
    } else if (name == "roll" || name == "pitch") {
      roles.push_back(DofRole::carried);
    } else {
      roles.push_back(DofRole::planned);
    }
  }
  return roles;
}

ToppraLimits plannedLimits(const ToppraLimits& given, const std::vector<DofRole>& roles) {
  ToppraLimits limits = given;
  constexpr double kNoLimit = std::numeric_limits<double>::infinity();
  for (std::size_t j = 0; j < roles.size() && static_cast<Eigen::Index>(j) < limits.velocity.size(); ++j) {
    if (roles[j] == DofRole::planned) continue;
    limits.velocity[static_cast<Eigen::Index>(j)] = kNoLimit;
    limits.acceleration[static_cast<Eigen::Index>(j)] = kNoLimit;
  }
  return limits;
}

std::vector<int> dofsWithRole(const std::vector<DofRole>& roles, DofRole role) {
  std::vector<int> dofs;
  for (std::size_t j = 0; j < roles.size(); ++j) {
    if (roles[j] == role) dofs.push_back(static_cast<int>(j));
  }
  return dofs;
}

}  // namespace bondline::planning
