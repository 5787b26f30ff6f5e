#include "bondline/api/request_framing.hpp"

#include <algorithm>
#include <cctype>

namespace bondline::api {
namespace {

bool isTokenCharacter(char c) {
  if (std::isalnum(static_cast<unsigned char>(c))) return true;
  return std::string_view("!#$%&'*+-.^_`|~").find(c) != std::string_view::npos;
}

bool isToken(std::string_view text) {
  return !text.empty() && std::all_of(text.begin(), text.end(), isTokenCharacter);
}

bool isOptionalWhitespace(char c) { return c == ' ' || c == '\t'; }

std::string_view trimmed(std::string_view text) {
  while (!text.empty() && isOptionalWhitespace(text.front())) text.remove_prefix(1);
  while (!text.empty() && isOptionalWhitespace(text.back())) text.remove_suffix(1);
  return text;
}

std::string lowercase(std::string_view text) {
  std::string lower(text);
  std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return std::tolower(c); });
  return lower;
}

FramingRefusal badRequest(std::string kind, const std::string& field, const std::string& reason) {
  return {std::move(kind), errorResponse(400, "bad_request", field + ": " + reason, {{field, reason}})};
}

// uri-host [":" port] (RFC 9110 section 7.2): the host name, lower case and
// without brackets; nothing when the value is not one.
std::optional<std::string> hostName(std::string_view authority) {
  std::string_view host = authority;
  std::string_view port;
  if (!host.empty() && host.front() == '[') {
    const std::size_t close = host.find(']');
    if (close == std::string_view::npos) return std::nullopt;
    const std::string_view literal = host.substr(1, close - 1);
    const std::string_view rest = host.substr(close + 1);
    if (literal.empty() || !std::all_of(literal.begin(), literal.end(), [](char c) {
          return std::isxdigit(static_cast<unsigned char>(c)) || c == ':' || c == '.';
        })) {
      return std::nullopt;
    }
    if (!rest.empty() && rest.front() != ':') return std::nullopt;
    port = rest.empty() ? rest : rest.substr(1);
    host = literal;
  } else {
    const std::size_t colon = host.find(':');
    if (colon != std::string_view::npos) {
      port = host.substr(colon + 1);
      host = host.substr(0, colon);
    }
    constexpr std::string_view kRegisteredNameExtras = "-._~%!$&'()*+,;=";
    if (host.empty() || !std::all_of(host.begin(), host.end(), [&](char c) {
          return std::isalnum(static_cast<unsigned char>(c)) || kRegisteredNameExtras.find(c) != std::string_view::npos;
        })) {
      return std::nullopt;
    }
  }
  if (port.size() > 5 || !std::all_of(port.begin(), port.end(), [](char c) { return std::isdigit(static_cast<unsigned char>(c)); })) {
    return std::nullopt;
  }
  return lowercase(host);
}

// "http://authority/path?query" -> the authority, and the target in origin form.
std::optional<FramingRefusal> toOriginForm(RequestFraming& framing, std::optional<std::string>& authority) {
  std::string& target = framing.target;
  if (target.empty() || target.front() == '/') return std::nullopt;
  if (target == "*") return badRequest("target_invalid",
                                       "target", "'*' is for OPTIONS, which this server does not offer");
  const std::size_t scheme_end = target.find("://");
  if (scheme_end == std::string::npos || lowercase(target.substr(0, scheme_end)) != "http") {
    return badRequest("target_invalid", "target", "must be a path ('/v1/...') or an absolute http:// URI");
  }
  const std::size_t authority_start = scheme_end + 3;
  const std::size_t path_start = target.find_first_of("/?#", authority_start);
  authority = target.substr(authority_start, path_start - authority_start);
  if (authority->find('@') != std::string::npos) return badRequest("target_invalid",
                                                                   "target", "must not carry user information");
  std::string rest = path_start == std::string::npos ? std::string() : target.substr(path_start);
  if (!rest.empty() && rest.front() == '#') return badRequest("target_invalid", "target", "must not carry a fragment");
  if (rest.empty() || rest.front() == '?') rest.insert(0, "/");
  target = std::move(rest);
  return std::nullopt;
}

std::optional<FramingRefusal> checkTransferCoding(const RequestFraming& framing) {
  if (framing.transfer_encodings.empty()) return std::nullopt;
  if (framing.version < 11) return badRequest("transfer_coding_invalid",
                                              "Transfer-Encoding", "is not allowed in an HTTP/1.0 request");
  std::vector<std::string> codings;
  for (const std::string& field : framing.transfer_encodings) {
    std::string_view rest = field;
    while (true) {
      const std::size_t comma = rest.find(',');
      const std::string_view item = trimmed(rest.substr(0, comma));
      if (!item.empty()) codings.push_back(lowercase(trimmed(item.substr(0, item.find(';')))));
      if (comma == std::string_view::npos) break;
      rest.remove_prefix(comma + 1);
    }
  }
  for (const std::string& coding : codings) {
    if (coding != "chunked") {
      HttpResponse refused = errorResponse(501, "not_implemented",
                                           "transfer coding '" + coding + "' is not supported (only chunked)",
                                           {{"Transfer-Encoding", "coding '" + coding + "' is not supported"}});
      refused.headers.emplace_back("Connection", "close");
      return FramingRefusal{"transfer_coding_unsupported", std::move(refused)};
    }
  }
  if (codings.size() != 1) return badRequest("transfer_coding_invalid",
                                             "Transfer-Encoding", "chunked must be given exactly once");
  return std::nullopt;
}

bool hostAllowed(const std::string& host, const FramingPolicy& policy) {
  if (policy.allowed_hosts.empty()) return true;
  return std::any_of(policy.allowed_hosts.begin(), policy.allowed_hosts.end(),
                     [&](const std::string& allowed) { return allowed == "*" || lowercase(allowed) == host; });
}

}  // namespace

std::optional<FramingRefusal> checkFraming(RequestFraming& framing, const FramingPolicy& policy) {
  if (framing.hosts.size() > 1) return badRequest("host_repeated",
                                                  "Host", "given " + std::to_string(framing.hosts.size()) + " times");
  if (framing.hosts.empty() && framing.version >= 11) return badRequest("host_missing",
                                                                        "Host", "is required in an HTTP/1.1 request");
  std::optional<std::string> host;
  if (!framing.hosts.empty()) {
    host = hostName(trimmed(framing.hosts.front()));
    if (!host) return badRequest("host_invalid",
                                 "Host", "'" + framing.hosts.front().substr(0, 100) + "' is not a host[:port]");
  }
  std::optional<std::string> authority;
  if (auto refused = toOriginForm(framing, authority)) return refused;
  if (authority) {
    // The target's authority is the one that counts (RFC 9112 section 3.2.2).
    host = hostName(*authority);
    if (!host) return badRequest("target_invalid",
                                 "target", "'" + authority->substr(0, 100) + "' is not a host[:port]");
  }
  if (host && !hostAllowed(*host, policy)) {
    return FramingRefusal{"host_not_allowed",
                          errorResponse(421, "misdirected_request",
                                        "this server does not answer for host '" + *host + "' (see --allowed-host)",
                                        {{"Host", "'" + *host + "' is not an allowed host name"}})};
  }
  if (framing.content_types.size() > 1) {
    return badRequest("content_type_repeated",
                      "Content-Type", "given " + std::to_string(framing.content_types.size()) + " times");
  }
  return checkTransferCoding(framing);
}

std::vector<std::string> defaultAllowedHosts(const std::string& listen_address) {
  std::vector<std::string> hosts{"localhost", "127.0.0.1", "::1"};
  const std::string address = lowercase(listen_address);
  if (address != "0.0.0.0" && address != "::" && std::find(hosts.begin(), hosts.end(), address) == hosts.end()) {
    hosts.push_back(address);
  }
  return hosts;
}

std::optional<MediaType> parseMediaType(std::string_view text) {
  text = trimmed(text);
  const std::size_t slash = text.find('/');
  if (slash == std::string_view::npos) return std::nullopt;
  std::size_t end = slash + 1;
  while (end < text.size() && isTokenCharacter(text[end])) ++end;
  MediaType media;
  if (!isToken(text.substr(0, slash)) || !isToken(text.substr(slash + 1, end - slash - 1))) return std::nullopt;
  media.type = lowercase(text.substr(0, slash));
  media.subtype = lowercase(text.substr(slash + 1, end - slash - 1));
  std::size_t at = end;
  const auto skipWhitespace = [&] {
    while (at < text.size() && isOptionalWhitespace(text[at])) ++at;
  };
  while (true) {
    skipWhitespace();
    if (at == text.size()) return media;
    if (text[at] != ';') return std::nullopt;
    ++at;
    skipWhitespace();
    if (at == text.size()) return media;  // a trailing ";" is allowed by the grammar's empty list elements
    const std::size_t name_start = at;
    while (at < text.size() && isTokenCharacter(text[at])) ++at;
    const std::string_view name = text.substr(name_start, at - name_start);
    if (name.empty() || at == text.size() || text[at] != '=') return std::nullopt;
    ++at;
    std::string value;
    if (at < text.size() && text[at] == '"') {
      ++at;
      bool closed = false;
      while (at < text.size()) {
        const char c = text[at++];
        if (c == '"') {
          closed = true;
          break;
        }
        if (c == '\\') {
          if (at == text.size()) return std::nullopt;
          value.push_back(text[at++]);
        } else {
          value.push_back(c);
        }
      }
      if (!closed) return std::nullopt;
    } else {
      const std::size_t value_start = at;
      while (at < text.size() && isTokenCharacter(text[at])) ++at;
      value = std::string(text.substr(value_start, at - value_start));
      if (value.empty()) return std::nullopt;
    }
    media.parameters.emplace_back(lowercase(name), std::move(value));
  }
}

std::string jsonContentTypeProblem(std::string_view content_type) {
  const std::string shown = "'" + std::string(content_type.substr(0, 100)) + "'";
  if (trimmed(content_type).empty()) return "the body must be application/json, and no Content-Type was given";
  const std::optional<MediaType> media = parseMediaType(content_type);
  if (!media) return "Content-Type " + shown + " is not a valid media type (type/subtype; parameters)";
  if (media->type != "application" || media->subtype != "json") return "the body must be application/json, got " + shown;
  bool charset_seen = false;
  for (const auto& [name, value] : media->parameters) {
    if (name != "charset") continue;
    if (charset_seen) return "Content-Type " + shown + " gives charset twice";
    charset_seen = true;
    if (lowercase(value) != "utf-8") return "the body must be UTF-8 JSON, got charset '" + value + "'";
  }
  return {};
}

}  // namespace bondline::api
