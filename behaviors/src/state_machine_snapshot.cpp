// Snapshot and restore of the engine's runtime state. States are written as
// paths, not numbers, so that a snapshot stays readable in a journal and a
// table that changed shape is refused instead of silently misread.
#include <cmath>
#include <nlohmann/json.hpp>
#include <set>

#include "bondline/behaviors/state_machine.hpp"

namespace bondline::behaviors {
namespace {

constexpr const char* kSnapshotFormat = "bondline.state_machine/1";

bool isFiniteNumber(const nlohmann::json& value) { return value.is_number() && std::isfinite(value.get<double>()); }

}  // namespace

nlohmann::json StateMachine::snapshot() const {
  nlohmann::json history = nlohmann::json::array();
  for (StateId state = 0; state < static_cast<StateId>(states_.size()); ++state) {
    if (history_records_[state] == kNoState) continue;
    history.push_back({{"state", pathOf(state)}, {"recorded", pathOf(history_records_[state])}});
  }
  nlohmann::json timers = nlohmann::json::array();
  for (const Timer& timer : timers_) {
    timers.push_back({{"name", timer.name},
                      {"deadline_s", timer.deadline_s},
                      {"owner", pathOf(timer.owner)},
                      {"sequence", timer.sequence}});
  }
  nlohmann::json result = {{"format", kSnapshotFormat},   {"now_s", now_},
                           {"active", activePath()},      {"history", std::move(history)},
                           {"timers", std::move(timers)}, {"next_timer_sequence", next_timer_sequence_}};
  result["context"] = codec_.save ? codec_.save() : nlohmann::json();
  return result;
}

Status<BehaviorCode> StateMachine::restore(const nlohmann::json& snapshot) {
  const auto fail = [](const std::string& message) { return failure(BehaviorCode::invalid_input, "snapshot: " + message); };
  if (running()) return fail("restore into a machine that has already started");
  if (!snapshot.is_object()) return fail("not a JSON object");
  if (!snapshot.contains("format") || !snapshot["format"].is_string() ||
      snapshot["format"].get<std::string>() != kSnapshotFormat) {
    return fail(std::string("format must be \"") + kSnapshotFormat + "\"");
  }
  if (!snapshot.contains("now_s") || !isFiniteNumber(snapshot["now_s"])) return fail("now_s must be a finite number");
  const double now = snapshot["now_s"].get<double>();

  if (!snapshot.contains("active") || !snapshot["active"].is_string()) return fail("active must be a state path");
  const std::string active_path = snapshot["active"].get<std::string>();
  const auto active = findState(active_path);
  if (!active) return fail("active: unknown state " + active_path);
  if (!states_[*active].children.empty()) return fail("active: " + active_path + " is not a leaf");

  std::vector<StateId> records(states_.size(), kNoState);
  if (!snapshot.contains("history") || !snapshot["history"].is_array()) return fail("history must be an array");
  for (const nlohmann::json& entry : snapshot["history"]) {
    if (!entry.is_object() || !entry.contains("state") || !entry["state"].is_string() || !entry.contains("recorded") ||
        !entry["recorded"].is_string()) {
      return fail("history entries need a state and a recorded path");
    }
    const std::string state_path = entry["state"].get<std::string>();
    const std::string recorded_path = entry["recorded"].get<std::string>();
    const auto state = findState(state_path);
    const auto recorded = findState(recorded_path);
    if (!state) return fail("history: unknown state " + state_path);
    if (!recorded) return fail("history of " + state_path + ": unknown state " + recorded_path);
    if (records[*state] != kNoState) return fail("history of " + state_path + " given twice");
    const HistoryKind kind = states_[*state].history;
    if (kind == HistoryKind::none) return fail("history: " + state_path + " has no history");
    if (kind == HistoryKind::shallow && states_[*recorded].parent != *state) {
      return fail("history of " + state_path + ": " + recorded_path + " is not a direct child");
    }
    if (kind == HistoryKind::deep &&
        (*recorded == *state || !isAncestorOrSelf(*state, *recorded) || !states_[*recorded].children.empty())) {
      return fail("history of " + state_path + ": " + recorded_path + " is not a leaf inside it");
    }
    records[*state] = *recorded;
  }

  std::vector<Timer> timers;
  std::set<std::string> timer_names;
  std::uint64_t highest_sequence = 0;
  if (!snapshot.contains("timers") || !snapshot["timers"].is_array()) return fail("timers must be an array");
  for (const nlohmann::json& entry : snapshot["timers"]) {
    if (!entry.is_object() || !entry.contains("name") || !entry["name"].is_string() || !entry.contains("owner") ||
        !entry["owner"].is_string() || !entry.contains("deadline_s") || !entry.contains("sequence") ||
        !entry["sequence"].is_number_unsigned()) {
      return fail("timers need a name, an owner, a deadline_s and a sequence");
    }
    const std::string name = entry["name"].get<std::string>();
    if (name.empty() || !timer_names.insert(name).second) return fail("timer names must be unique and not empty");
    if (!isFiniteNumber(entry["deadline_s"])) return fail("timer " + name + ": deadline_s must be a finite number");
    const std::string owner_path = entry["owner"].get<std::string>();
    const auto owner = findState(owner_path);
    if (!owner) return fail("timer " + name + ": unknown owner " + owner_path);
    if (!isAncestorOrSelf(*owner, *active)) return fail("timer " + name + ": owner " + owner_path + " is not active");
    const auto sequence = entry["sequence"].get<std::uint64_t>();
    highest_sequence = std::max(highest_sequence, sequence + 1);
    timers.push_back(Timer{name, entry["deadline_s"].get<double>(), *owner, sequence});
  }
  if (!snapshot.contains("next_timer_sequence") || !snapshot["next_timer_sequence"].is_number_unsigned()) {
    return fail("next_timer_sequence must be an unsigned integer");
  }
  const auto next_sequence = snapshot["next_timer_sequence"].get<std::uint64_t>();
  if (next_sequence < highest_sequence) return fail("next_timer_sequence is below a pending timer's sequence");

  const nlohmann::json context = snapshot.value("context", nlohmann::json());
  if (codec_.load) {
    if (context.is_null()) return fail("context is missing");
    const Status<BehaviorCode> loaded = codec_.load(context);
    if (!loaded.ok()) return fail("context: " + loaded.message());
  } else if (!context.is_null()) {
    return fail("context given but the machine has no context codec");
  }

  now_ = now;
  leaf_ = *active;
  history_records_ = std::move(records);
  timers_ = std::move(timers);
  next_timer_sequence_ = next_sequence;
  return {};
}

}  // namespace bondline::behaviors
