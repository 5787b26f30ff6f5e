#pragma once
// The steps from a parsed Beast header to the request the router sees, shared
// by the server's sessions (http_server.cpp) and replayConnection
// (request_reader.cpp), the two translation units that include Beast.
#include <boost/beast/core/error.hpp>
#include <boost/beast/http/message.hpp>

#include <optional>

#include "bondline/api/request_reader.hpp"

namespace bondline::api {

struct HeaderReading {
  HttpRequest request;                 // without its body
  std::optional<EarlyRefusal> refusal;  // set: answer it and close; `request` is not filled
};

// `header_bytes`: what the header took on the wire, checked against the
// limit whatever the parser's own limit made of the way the bytes arrived.
HeaderReading readRequestHeader(const boost::beast::http::request_header<>& header, std::size_t header_bytes,
                                const ReadLimits& limits, const FramingPolicy& policy);

// The answer to a failed read: 431, 413 or 400 (malformed); nothing when
// there is nobody to answer (the peer went away, timed out, the socket failed).
std::optional<EarlyRefusal> refusalOfReadError(const boost::beast::error_code& error, const ReadLimits& limits);

}  // namespace bondline::api
