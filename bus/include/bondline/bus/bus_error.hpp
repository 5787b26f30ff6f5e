#pragma once
// How the bus reports failure. Setting up (domain, participant, writer, reader)
// throws BusError: nothing can run without them, and the message names the DDS
// call and its return code. Publishing returns a PublishResult value: a message
// that fails validation, or a write that fails, is the caller's to handle.
#include <cstdint>
#include <stdexcept>
#include <string>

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

struct PublishResult {
  enum class Code : std::uint8_t {
    ok = 0,
    invalid_message,  // not sent: a non-finite number, an empty or too long string, an unknown enum
    dds_error,        // dds_write failed; `message` names the return code
  };
  Code code = Code::ok;
  std::string message;

  bool ok() const { return code == Code::ok; }
};

}  // namespace bondline::bus
