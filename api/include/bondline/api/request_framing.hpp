#pragma once
// The HTTP/1.1 rules a request must keep before any route looks at it, over
// plain values (the Beast server fills them in from the header it parsed, the
// tests build them by hand): exactly one Host, naming this server; at most one
// Content-Type, a valid media type (RFC 9110 section 8.3.1); no transfer coding
// but "chunked"; the target in origin form (an absolute-form target, RFC 9112
// section 3.2.2, is turned into one and its authority takes the Host's place).
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "bondline/api/router.hpp"

namespace bondline::api {

// What the checks need of a request header, as received.
struct RequestFraming {
  unsigned version = 11;                        // 10 = HTTP/1.0, 11 = HTTP/1.1
  std::string target;                           // becomes origin-form ("/path?query") when accepted
  std::vector<std::string> hosts;               // every Host field's value
  std::vector<std::string> content_types;       // every Content-Type field's value
  std::vector<std::string> transfer_encodings;  // every Transfer-Encoding field's value
};

struct FramingPolicy {
  // Host names (without port, lower case; IPv6 without brackets) this server
  // answers to; "*" or an empty list: any. A request naming another host is
  // refused with 421, so a web page that rebinds a DNS name to this address
  // cannot drive the service from a browser.
  std::vector<std::string> allowed_hosts;
};

// A request refused by these rules: the answer (400, 421 or 501, naming the
// field and the reason) and the refusal's kind as the metrics count it
// (bondline_http_refusals_total's reason): host_missing, host_repeated,
// host_invalid, host_not_allowed, target_invalid, content_type_repeated,
// transfer_coding_unsupported, transfer_coding_invalid.
struct FramingRefusal {
  std::string reason;
  HttpResponse response;
};

// The refusal, or nothing when the request may go on; `framing.target` is
// then in origin form.
[[nodiscard]] std::optional<FramingRefusal> checkFraming(RequestFraming& framing, const FramingPolicy& policy);

// The host names a server listening on `listen_address` answers to by default:
// that address (unless it is a wildcard), "localhost", "127.0.0.1" and "::1".
std::vector<std::string> defaultAllowedHosts(const std::string& listen_address);

// A media type "type/subtype *( OWS ; OWS name=value )", names lower-cased,
// quoted values unquoted. Nothing when the text is not one.
struct MediaType {
  std::string type;
  std::string subtype;
  std::vector<std::pair<std::string, std::string>> parameters;
};
std::optional<MediaType> parseMediaType(std::string_view text);

// Whether a Content-Type names JSON the API can read: application/json with no
// charset or charset=utf-8 (any case, quoted or not); "" when it does, else why not.
std::string jsonContentTypeProblem(std::string_view content_type);

}  // namespace bondline::api
