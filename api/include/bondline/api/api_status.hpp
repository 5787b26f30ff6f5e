#pragma once
// Why the API layer could not set itself up (core/result.hpp holds the shape).
// Requests are answered with ServiceReply, an HTTP answer rather than an
// error; this is for options, addresses and the server's start.
#include "bondline/core/result.hpp"

namespace bondline::api {

enum class ApiCode {
  ok,
  invalid_option,  // an option or address that is not valid; the message names it
  cannot_listen,   // the server could not bind or listen on the address
};

}  // namespace bondline::api
