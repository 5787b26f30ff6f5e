// The client's only Boost.Beast translation unit. Each call runs its own
// io_context: resolve, connect, write, read, every step under tcp_stream's
// timeout, so nothing blocks longer than asked.
#include "bondline/api/http_client.hpp"

#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>

namespace bondline::api {
namespace {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
using tcp = asio::ip::tcp;

constexpr std::size_t kMaximumResponseBytes = 64 * 1024 * 1024;

http::request<http::string_body> makeRequest(const ClientOptions& options, const std::string& method,
                                             const std::string& target, const std::string& body,
                                             const std::string& content_type,
                                             const std::vector<std::pair<std::string, std::string>>& extra) {
  http::request<http::string_body> request;
  request.version(11);
  const http::verb verb = http::string_to_verb(method);
  if (verb == http::verb::unknown) {
    request.method_string(method);
  } else {
    request.method(verb);
  }
  request.target(target);
  const bool ipv6_literal = options.host.find(':') != std::string::npos;
  request.set(http::field::host, (ipv6_literal ? "[" + options.host + "]" : options.host) + ":" + std::to_string(options.port));
  request.set(http::field::user_agent, "bondline-mission-client");
  if (!options.bearer_token.empty()) request.set(http::field::authorization, "Bearer " + options.bearer_token);
  if (!body.empty() && !content_type.empty()) request.set(http::field::content_type, content_type);
  for (const auto& [name, value] : extra) request.set(name, value);
  request.body() = body;
  request.keep_alive(false);
  request.prepare_payload();
  return request;
}

void copyHeaders(const http::response_header<>& header, std::vector<std::pair<std::string, std::string>>& out,
                 std::string& content_type) {
  for (const auto& field : header) out.emplace_back(std::string(field.name_string()), std::string(field.value()));
  content_type = std::string(header[http::field::content_type]);
}

// Resolves and connects, then calls `next` (on success) inside the context.
template <class Next>
void connect(tcp::resolver& resolver, beast::tcp_stream& stream, const ClientOptions& options, std::string& error,
             Next next) {
  resolver.async_resolve(options.host, std::to_string(options.port),
                         [&, next](beast::error_code failure, tcp::resolver::results_type results) {
                           if (failure) {
                             error = "cannot resolve " + options.host + ": " + failure.message();
                             return;
                           }
                           stream.expires_after(options.timeout);
                           stream.async_connect(results, [&, next](beast::error_code connect_failure,
                                                                   const tcp::endpoint&) {
                             if (connect_failure) {
                               error = "cannot connect to " + options.host + ":" + std::to_string(options.port) +
                                       ": " + connect_failure.message();
                               return;
                             }
                             next();
                           });
                         });
}

}  // namespace

Status<ApiCode> parseServerAddress(const std::string& text, ClientOptions& options) {
  std::string rest = text;
  if (rest.rfind("https://", 0) == 0) return failure(ApiCode::invalid_option, "--server: https is not supported");
  if (rest.rfind("http://", 0) == 0) rest = rest.substr(7);
  while (!rest.empty() && rest.back() == '/') rest.pop_back();
  const std::size_t colon = rest.rfind(':');
  std::string host = colon == std::string::npos ? rest : rest.substr(0, colon);
  const std::string port = colon == std::string::npos ? "8080" : rest.substr(colon + 1);
  if (host.size() >= 2 && host.front() == '[' && host.back() == ']') host = host.substr(1, host.size() - 2);
  if (host.empty() || port.empty() || port.size() > 5 || port.find_first_not_of("0123456789") != std::string::npos ||
      std::stoul(port) == 0 || std::stoul(port) > 65535) {
    return failure(ApiCode::invalid_option, "--server '" + text + "': expected http://HOST:PORT");
  }
  options.host = host;
  options.port = static_cast<std::uint16_t>(std::stoul(port));
  return {};
}

std::string ClientResponse::header(const std::string& name) const {
  for (const auto& [key, value] : headers) {
    if (beast::iequals(key, name)) return value;
  }
  return {};
}

ClientResponse HttpClient::request(const std::string& method, const std::string& target, const std::string& body,
                                   const std::string& content_type,
                                   const std::vector<std::pair<std::string, std::string>>& extra_headers) const {
  asio::io_context context;
  tcp::resolver resolver(context);
  beast::tcp_stream stream(context);
  beast::flat_buffer buffer;
  http::response_parser<http::string_body> parser;
  parser.body_limit(kMaximumResponseBytes);
  auto message = makeRequest(options_, method, target, body, content_type, extra_headers);
  ClientResponse response;
  const auto read = [&] {
    stream.expires_after(options_.timeout);
    http::async_read(stream, buffer, parser, [&](beast::error_code failure, std::size_t) {
      if (failure) {
        response.error = "no answer: " + failure.message();
        return;
      }
      const auto& answer = parser.get();
      response.status = static_cast<int>(answer.result_int());
      copyHeaders(answer.base(), response.headers, response.content_type);
      response.body = answer.body();
    });
  };
  connect(resolver, stream, options_, response.error, [&] {
    stream.expires_after(options_.timeout);
    // Read even when the write fails: the server may have answered early (413) and stopped reading.
    http::async_write(stream, message, [&](beast::error_code, std::size_t) { read(); });
  });
  context.run();
  return response;
}

StreamOutcome HttpClient::streamEvents(const std::string& target, const std::optional<std::string>& last_event_id,
                                       const std::function<bool(const ServerSentEvent&)>& on_event,
                                       std::chrono::milliseconds idle_timeout) const {
  asio::io_context context;
  tcp::resolver resolver(context);
  beast::tcp_stream stream(context);
  beast::flat_buffer buffer;
  http::response_parser<http::string_body> parser;
  parser.body_limit(kMaximumResponseBytes);
  std::vector<std::pair<std::string, std::string>> headers{{"Accept", "text/event-stream"}};
  if (last_event_id) headers.emplace_back("Last-Event-ID", *last_event_id);
  auto message = makeRequest(options_, "GET", target, {}, {}, headers);
  StreamOutcome outcome;
  if (last_event_id) outcome.last_event_id = *last_event_id;
  ServerSentEventParser events;
  std::array<char, 8192> chunk{};

  // Hands the parsed events over; false when the caller wants to stop.
  const auto deliver = [&](std::string_view bytes) {
    for (const ServerSentEvent& event : events.feed(bytes)) {
      outcome.last_event_id = event.id;
      if (!on_event(event)) {
        outcome.stopped = true;
        return false;
      }
    }
    if (events.overflowed()) {
      outcome.error = "an event over " + std::to_string(ServerSentEventParser::kMaximumEventBytes) +
                      " bytes: not an event stream this client reads";
      return false;
    }
    return true;
  };
  std::function<void()> read_more = [&] {
    stream.expires_after(idle_timeout);
    stream.async_read_some(asio::buffer(chunk), [&](beast::error_code failure, std::size_t bytes) {
      if (failure == asio::error::eof) {
        outcome.ended_by_server = true;
        return;
      }
      if (failure) {
        outcome.error = failure == beast::error::timeout
                            ? "nothing arrived for " + std::to_string(idle_timeout.count()) + " ms"
                            : "the stream broke: " + failure.message();
        return;
      }
      if (!deliver(std::string_view(chunk.data(), bytes))) return stream.close();
      read_more();
    });
  };
  connect(resolver, stream, options_, outcome.error, [&] {
    stream.expires_after(options_.timeout);
    http::async_write(stream, message, [&](beast::error_code failure, std::size_t) {
      if (failure) {
        outcome.error = "cannot send the request: " + failure.message();
        return;
      }
      http::async_read_header(stream, buffer, parser, [&](beast::error_code header_failure, std::size_t) {
        if (header_failure) {
          outcome.error = "no answer: " + header_failure.message();
          return;
        }
        outcome.status = static_cast<int>(parser.get().result_int());
        if (outcome.status != 200) {
          http::async_read(stream, buffer, parser, [&](beast::error_code, std::size_t) {
            outcome.body = parser.get().body();
          });
          return;
        }
        // Bytes that came with the header belong to the stream.
        const std::string early = beast::buffers_to_string(buffer.data());
        buffer.consume(buffer.size());
        if (!early.empty() && !deliver(early)) return stream.close();
        read_more();
      });
    });
  });
  context.run();
  return outcome;
}

}  // namespace bondline::api
