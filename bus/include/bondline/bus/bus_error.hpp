#pragma once
// How the bus reports failure. Setting up (domain, participant, writer, reader)
// throws BusError: nothing can run without them, and the message names the DDS
// call and its return code. Publishing and the health monitor's update return
// a Status/Result with a BusCode (core/result.hpp): a message that fails
// validation, a write that fails or a bad time is the caller's to handle.
#include <cstdint>
#include <stdexcept>
#include <string>

#include "bondline/core/result.hpp"

namespace bondline::bus {

class BusError : public std::runtime_error {
 public:
  // `call` is the DDS function (or the bus step) that failed, `return_code` its
  // DDS return code (0 when the failure is ours, not DDS's).
  BusError(const std::string& call, std::int32_t return_code, const std::string& detail);

  const std::string& call() const { return call_; }
  std::int32_t returnCode() const { return return_code_; }

 private:
  std::string call_;
  std::int32_t return_code_;
};

enum class BusCode : std::uint8_t {
  ok = 0,
  invalid_message,  // not sent: a non-finite number, an empty or too long string, an unknown enum
  dds_error,        // dds_write failed; the message names the return code
  invalid_time,     // a time that is not finite; nothing was taken
};

}  // namespace bondline::bus
