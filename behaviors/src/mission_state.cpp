#include "bondline/behaviors/mission_state.hpp"

#include "bondline/behaviors/mission_command.hpp"

#include <array>

namespace bondline::behaviors {
namespace {

struct PhaseName {
  MissionPhase phase;
  const char* name;
};

constexpr std::array<PhaseName, 7> kPhases{{{MissionPhase::preflight, "preflight"},
                                            {MissionPhase::spray, "spray"},
                                            {MissionPhase::detect, "detect"},
                                            {MissionPhase::approach, "approach"},
                                            {MissionPhase::contact, "contact"},
                                            {MissionPhase::cure, "cure"},
                                            {MissionPhase::detach, "detach"}}};

struct StateName {
  MissionState state;
  const char* text;
  std::optional<MissionPhase> phase;
  const char* step;
};

// The naming table: every state's text, as views, events and the journal show it.
constexpr std::array<StateName, 19> kStates{{
    {MissionState::not_started, "", std::nullopt, ""},
    {MissionState::queued, "queued", std::nullopt, ""},
    {MissionState::preflight, "preflight", MissionPhase::preflight, ""},
    {MissionState::spray_transit, "spray/transit", MissionPhase::spray, "transit"},
    {MissionState::spray_spraying, "spray/spraying", MissionPhase::spray, "spraying"},
    {MissionState::spray_clear, "spray/clear", MissionPhase::spray, "clear"},
    {MissionState::detect_transit, "detect/transit", MissionPhase::detect, "transit"},
    {MissionState::detect_search, "detect/search", MissionPhase::detect, "search"},
    {MissionState::detect_lock, "detect/lock", MissionPhase::detect, "lock"},
    {MissionState::approach, "approach", MissionPhase::approach, ""},
    {MissionState::contact, "contact", MissionPhase::contact, ""},
    {MissionState::cure_hold, "cure/hold", MissionPhase::cure, "hold"},
    {MissionState::cure_recover, "cure/recover", MissionPhase::cure, "recover"},
    {MissionState::detach, "detach", MissionPhase::detach, ""},
    {MissionState::paused, "paused", std::nullopt, ""},
    {MissionState::completed, "completed", std::nullopt, ""},
    {MissionState::aborted, "aborted", std::nullopt, ""},
    {MissionState::failed, "failed", std::nullopt, ""},
    {MissionState::interrupted, "interrupted", std::nullopt, ""},
}};

const StateName& entryOf(MissionState state) {
  for (const StateName& entry : kStates) {
    if (entry.state == state) return entry;
  }
  return kStates.front();
}

}  // namespace

const char* missionPhaseName(MissionPhase phase) {
  for (const PhaseName& entry : kPhases) {
    if (entry.phase == phase) return entry.name;
  }
  return "";
}

std::optional<MissionPhase> missionPhaseFromName(std::string_view name) {
  for (const PhaseName& entry : kPhases) {
    if (name == entry.name) return entry.phase;
  }
  return std::nullopt;
}

std::optional<MissionPhase> MissionStatePath::phase() const { return entryOf(state_).phase; }

std::string_view MissionStatePath::step() const { return entryOf(state_).step; }

bool MissionStatePath::ended() const {
  return state_ == MissionState::completed || state_ == MissionState::aborted || state_ == MissionState::failed ||
         state_ == MissionState::interrupted;
}

std::string MissionStatePath::text() const { return entryOf(state_).text; }

std::optional<MissionStatePath> MissionStatePath::fromText(std::string_view text) {
  if (text.empty()) return std::nullopt;
  for (const StateName& entry : kStates) {
    if (text == entry.text) return MissionStatePath(entry.state);
  }
  return std::nullopt;
}

const char* missionCommandName(MissionCommandKind kind) {
  switch (kind) {
    case MissionCommandKind::pause: return "pause";
    case MissionCommandKind::resume: return "resume";
    case MissionCommandKind::abort: return "abort";
  }
  return "";
}

std::optional<MissionCommandKind> missionCommandFromName(std::string_view name) {
  for (const MissionCommandKind kind : {MissionCommandKind::pause, MissionCommandKind::resume, MissionCommandKind::abort}) {
    if (name == missionCommandName(kind)) return kind;
  }
  return std::nullopt;
}

}  // namespace bondline::behaviors
