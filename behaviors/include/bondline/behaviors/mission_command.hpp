#pragma once
// An operator's command to a running mission, as a value from the HTTP route
// down to the mission machine: nothing on the way dispatches on a name. The
// name exists where the command leaves the process (the event stream, the
// journal) and where it comes in (the route's path segment).
#include <optional>
#include <string>
#include <string_view>

namespace bondline::behaviors {

enum class MissionCommandKind { pause, resume, abort };

const char* missionCommandName(MissionCommandKind kind);
std::optional<MissionCommandKind> missionCommandFromName(std::string_view name);

struct MissionCommand {
  MissionCommandKind kind = MissionCommandKind::pause;
  std::string reason;  // abort only: why, as the mission's outcome will say

  static MissionCommand pause() { return {MissionCommandKind::pause, {}}; }
  static MissionCommand resume() { return {MissionCommandKind::resume, {}}; }
  static MissionCommand abort(std::string reason) { return {MissionCommandKind::abort, std::move(reason)}; }
};

}  // namespace bondline::behaviors
