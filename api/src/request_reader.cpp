// Beast's request parser over bytes in memory (replayConnection) and the
// header translation the server's sessions share. Only the parser's headers:
// no sockets, no Asio I/O.
#include "bondline/api/request_reader.hpp"

#include <boost/asio/buffer.hpp>
#include <boost/beast/http/error.hpp>
#include <boost/beast/http/parser.hpp>
#include <boost/beast/http/string_body.hpp>

#include "request_header.hpp"

namespace bondline::api {
namespace {

namespace beast = boost::beast;
namespace http = beast::http;

std::vector<std::string> fieldValues(const http::fields& fields, http::field name) {
  std::vector<std::string> values;
  for (auto [at, end] = fields.equal_range(name); at != end; ++at) values.emplace_back(at->value());
  return values;
}

EarlyRefusal headerTooLarge(const ReadLimits& limits) {
  return {"header_too_large",
          errorResponse(431, "request_header_fields_too_large",
                        "the request headers exceed " + std::to_string(limits.max_header_bytes) + " bytes")};
}

// Feeds `bytes` from `at` to the parser until `done` says it has what it
// needs. False when the bytes end first; `error` is set when they are refused.
template <class Done>
bool feed(http::request_parser<http::string_body>& parser, std::string_view bytes, std::size_t& at,
          beast::error_code& error, Done done) {
  while (!done()) {
    if (at == bytes.size()) return false;
    const std::size_t used = parser.put(boost::asio::const_buffer(bytes.data() + at, bytes.size() - at), error);
    at += used;
    if (error == http::error::need_more) {
      error = {};
      if (used == 0) return false;  // the parser waits for bytes that never come
    } else if (error) {
      return true;
    }
  }
  return true;
}

}  // namespace

HeaderReading readRequestHeader(const http::request_header<>& header, std::size_t header_bytes, const ReadLimits& limits,
                                const FramingPolicy& policy) {
  HeaderReading reading;
  // The limit on the whole header by the bytes it took, whatever the parser's
  // own limit did with the way they arrived (issue 15 saw 12 KiB pass in one
  // write; Boost 1.74 here refuses every pattern in the tests).
  if (header_bytes > limits.max_header_bytes) {
    reading.refusal = headerTooLarge(limits);
    return reading;
  }
  RequestFraming framing{header.version(), std::string(header.target()), fieldValues(header, http::field::host),
                         fieldValues(header, http::field::content_type),
                         fieldValues(header, http::field::transfer_encoding)};
  if (auto refused = checkFraming(framing, policy)) {
    reading.refusal = EarlyRefusal{std::move(refused->reason), std::move(refused->response)};
    return reading;
  }
  HttpRequest& request = reading.request;
  request.method = std::string(header.method_string());
  request.target = std::move(framing.target);
  request.content_type = framing.content_types.empty() ? std::string() : framing.content_types.front();
  request.authorization = std::string(header[http::field::authorization]);
  request.if_none_match = std::string(header[http::field::if_none_match]);
  if (const auto found = header.find("Last-Event-ID"); found != header.end()) {
    request.last_event_id = std::string(found->value());
  }
  return reading;
}

std::optional<EarlyRefusal> refusalOfReadError(const beast::error_code& error, const ReadLimits& limits) {
  if (error == http::error::header_limit) return headerTooLarge(limits);
  if (error == http::error::body_limit) {
    return EarlyRefusal{"body_too_large", errorResponse(413, "payload_too_large",
                                                        "the body exceeds " + std::to_string(limits.max_body_bytes) +
                                                            " bytes")};
  }
  if (error.category() == beast::error_code(http::error::end_of_stream).category() &&
      error != http::error::end_of_stream && error != http::error::partial_message) {
    return EarlyRefusal{"malformed", errorResponse(400, "bad_request", "malformed HTTP request: " + error.message())};
  }
  return std::nullopt;
}

ConnectionReplay replayConnection(std::string_view bytes, const Router& router, const ReadLimits& limits,
                                  const FramingPolicy& policy) {
  ConnectionReplay replay;
  const auto end = [&](HttpResponse response) {
    replay.responses.push_back(std::move(response));
    replay.closed = true;
    return replay;
  };
  const auto refuse = [&](EarlyRefusal refusal) {
    replay.refusal = std::move(refusal.reason);
    return end(std::move(refusal.response));
  };
  while (!bytes.empty()) {
    http::request_parser<http::string_body> parser;
    parser.header_limit(static_cast<std::uint32_t>(limits.max_header_bytes));
    parser.body_limit(limits.max_body_bytes);
    parser.eager(false);
    beast::error_code error;
    std::size_t at = 0;
    const bool header_read = feed(parser, bytes, at, error, [&] { return parser.is_header_done(); });
    if (error) {
      if (auto refusal = refusalOfReadError(error, limits)) return refuse(std::move(*refusal));
      replay.closed = true;
      return replay;
    }
    if (!header_read) {
      replay.unread_bytes = bytes.size();
      return replay;
    }
    HeaderReading reading = readRequestHeader(parser.get(), at, limits, policy);
    if (reading.refusal) return refuse(std::move(*reading.refusal));
    HttpRequest request = std::move(reading.request);
    if (!parser.is_done()) {
      // (The reserve's rule, HttpServer's, needs a connection's admission: not replayed.)
      if (auto refused = router.refuseBeforeBody(request)) return end(std::move(*refused));
      parser.eager(true);
      const bool body_read = feed(parser, bytes, at, error, [&] { return parser.is_done(); });
      if (error) {
        if (auto refusal = refusalOfReadError(error, limits)) return refuse(std::move(*refusal));
        replay.closed = true;
        return replay;
      }
      if (!body_read) {
        replay.unread_bytes = bytes.size();
        return replay;
      }
    }
    request.body = std::move(parser.get().body());
    bytes.remove_prefix(at);
    const bool keep_alive = parser.get().keep_alive();
    const bool head = parser.get().method() == http::verb::head;
    HttpResponse response = router.handle(request);
    if (head) {  // the same header, no body (and no stream)
      response.body.clear();
      response.stream.reset();
    }
    if (response.stream || !keep_alive) return end(std::move(response));
    replay.responses.push_back(std::move(response));
  }
  return replay;
}

}  // namespace bondline::api
