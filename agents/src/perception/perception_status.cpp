#include "bondline/agents/perception/perception_status.hpp"

namespace bondline::perception {

const char* toString(PerceptionCode code) {
  switch (code) {
    case PerceptionCode::ok: return "ok";
    case PerceptionCode::invalid_input: return "invalid input";
    case PerceptionCode::insufficient_depth: return "insufficient depth";
    case PerceptionCode::no_plane: return "no plane";
    case PerceptionCode::out_of_order: return "out of order";
  }
  return "unknown";
}

}  // namespace bondline::perception
