#include "dds_call.hpp"

#include "bondline/bus/bus_error.hpp"

namespace bondline::bus {
namespace {

std::string describe(const std::string& call, std::int32_t return_code, const std::string& detail) {
  std::string text = call + " failed";
  if (return_code != 0) {
    text += " with " + std::string(dds_strretcode(return_code)) + " (" + std::to_string(return_code) + ")";
  }
  if (!detail.empty()) text += ": " + detail;
  return text;
}

}  // namespace

BusError::BusError(const std::string& call, std::int32_t return_code, const std::string& detail)
    : std::runtime_error(describe(call, return_code, detail)), call_(call), return_code_(return_code) {}

namespace detail {

dds_entity_t checkEntity(dds_entity_t result, const char* call, const std::string& detail) {
  if (result < 0) throw BusError(call, result, detail);
  return result;
}

void checkReturn(dds_return_t result, const char* call, const std::string& detail) {
  if (result < 0) throw BusError(call, result, detail);
}

EntityNode::~EntityNode() {
  // Deleting a participant deletes its writers and readers; a handle whose
  // parent was deleted first reports ALREADY_DELETED, which is harmless here.
  (void)dds_delete(entity);
}

}  // namespace detail
}  // namespace bondline::bus
