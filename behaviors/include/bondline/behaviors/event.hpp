#pragma once
// An event for the state machine: a name that transitions are declared against,
// and any payload the sender wants the guards and actions to see. Names are
// strings so that a transition log or a journal can say what happened without a
// table of numbers.
#include <any>
#include <string>
#include <utility>

namespace bondline::behaviors {

struct Event {
  std::string name;
  std::any payload;

  Event() = default;
  explicit Event(std::string event_name) : name(std::move(event_name)) {}
  template <class Payload>
  Event(std::string event_name, Payload value) : name(std::move(event_name)), payload(std::move(value)) {}

  // nullptr when the payload is absent or of another type.
  template <class Payload>
  const Payload* payloadAs() const {
    return std::any_cast<Payload>(&payload);
  }
};

// The payload of the event a timer fires.
struct TimerExpired {
  std::string timer;
  double deadline_s = 0.0;
};

// The cause handed to the entry actions when the machine starts.
inline constexpr const char* kStartEventName = "start";

}  // namespace bondline::behaviors
