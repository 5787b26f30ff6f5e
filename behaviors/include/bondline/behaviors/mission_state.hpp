#pragma once
// Where a sensor-mount mission is, as a value: its phase and step while it
// works, or queued, paused, ended. Code compares these, never text; the text
// ("cure/hold") exists only where it leaves the process (JSON views, events,
// the journal, logs) and is made and read back here, in one naming table.
#include <array>
#include <optional>
#include <string>
#include <string_view>

namespace bondline::behaviors {

// The mission's top-level phases, in the order a mission passes them.
enum class MissionPhase { preflight, spray, detect, approach, contact, cure, detach };
inline constexpr std::array<MissionPhase, 7> kMissionPhases{MissionPhase::preflight, MissionPhase::spray,
                                                            MissionPhase::detect,    MissionPhase::approach,
                                                            MissionPhase::contact,   MissionPhase::cure,
                                                            MissionPhase::detach};

const char* missionPhaseName(MissionPhase phase);
std::optional<MissionPhase> missionPhaseFromName(std::string_view name);

// Every place a mission can be (the machine's leaves, and the service's
// queued and interrupted).
enum class MissionState {
  not_started,  // a machine before start(); has no text and never leaves the process
  queued,       // submitted, waiting for its vehicles
  preflight,
  spray_transit,
  spray_spraying,
  spray_clear,
  detect_transit,
  detect_search,
  detect_lock,
  approach,
  contact,
  cure_hold,
  cure_recover,
  detach,
  paused,
  completed,
  aborted,
  failed,
  interrupted,  // a service restarted and no agent confirmed the mission
};

class MissionStatePath {
 public:
  constexpr MissionStatePath() = default;
  constexpr MissionStatePath(MissionState state) : state_(state) {}  // NOLINT: a state is a path

  constexpr MissionState state() const { return state_; }
  // The working phase (none while queued, paused, ended or not started).
  std::optional<MissionPhase> phase() const;
  bool in(MissionPhase phase) const { return this->phase() == phase; }
  // The step within the phase, e.g. "hold"; empty for a phase without steps.
  std::string_view step() const;
  bool ended() const;  // completed, aborted, failed or interrupted

  // "cure/hold", "preflight", "paused", ...; empty for not_started.
  std::string text() const;
  // The path a text names; nullopt for anything else (the empty text included).
  static std::optional<MissionStatePath> fromText(std::string_view text);

  friend constexpr bool operator==(MissionStatePath a, MissionStatePath b) { return a.state_ == b.state_; }

 private:
  MissionState state_ = MissionState::not_started;
};

}  // namespace bondline::behaviors
