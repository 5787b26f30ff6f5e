#include "bondline/core/mission_messages.hpp"

#include <array>
#include <utility>

namespace bondline {
namespace {

constexpr std::array<std::pair<SkillKind, const char*>, 11> kSkillNames{{
    {SkillKind::none, "none"},
    {SkillKind::take_off, "take_off"},
    {SkillKind::go_to, "go_to"},
    {SkillKind::hover, "hover"},
    {SkillKind::spray, "spray"},
    {SkillKind::survey, "survey"},
    {SkillKind::approach, "approach"},
    {SkillKind::contact, "contact"},
    {SkillKind::hold, "hold"},
    {SkillKind::detach, "detach"},
    {SkillKind::land, "land"},
}};

constexpr std::array<std::pair<SkillFailure, const char*>, 11> kFailureNames{{
    {SkillFailure::none, "none"},
    {SkillFailure::rejected, "rejected"},
    {SkillFailure::cancelled, "cancelled"},
    {SkillFailure::preempted, "preempted"},
    {SkillFailure::planning, "planning"},
    {SkillFailure::not_settled, "not_settled"},
    {SkillFailure::no_contact, "no_contact"},
    {SkillFailure::not_in_contact, "not_in_contact"},
    {SkillFailure::contact_lost, "contact_lost"},
    {SkillFailure::invalid_setpoint, "invalid_setpoint"},
    {SkillFailure::off_resin, "off_resin"},
}};

}  // namespace

const char* skillFailureName(SkillFailure failure) {
  for (const auto& [candidate, name] : kFailureNames) {
    if (candidate == failure) return name;
  }
  return "unknown";
}

std::optional<SkillFailure> skillFailureFromName(const std::string& name) {
  for (const auto& [candidate, candidate_name] : kFailureNames) {
    if (name == candidate_name) return candidate;
  }
  return std::nullopt;
}

const char* skillKindName(SkillKind kind) {
  for (const auto& [candidate, name] : kSkillNames) {
    if (candidate == kind) return name;
  }
  return "unknown";
}

std::optional<SkillKind> skillKindFromName(const std::string& name) {
  for (const auto& [candidate, candidate_name] : kSkillNames) {
    if (name == candidate_name) return candidate;
  }
  return std::nullopt;
}

const char* skillStateName(SkillState state) {
  switch (state) {
    case SkillState::accepted: return "accepted";
    case SkillState::running: return "running";
    case SkillState::succeeded: return "succeeded";
    case SkillState::failed: return "failed";
    case SkillState::cancelled: return "cancelled";
  }
  return "unknown";
}

}  // namespace bondline
