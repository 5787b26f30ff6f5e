#include "bondline/agents/perception/perception_status.hpp"

namespace bondline::perception {

const char* toString(PerceptionStatus status) {
  switch (status) {
    case PerceptionStatus::ok: return "ok";
    case PerceptionStatus::invalid_input: return "invalid input";
    case PerceptionStatus::insufficient_depth: return "insufficient depth";
    case PerceptionStatus::no_plane: return "no plane";
  }
  return "unknown";
}

}  // namespace bondline::perception
