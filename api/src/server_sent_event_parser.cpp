// The text/event-stream framing, as the WHATWG HTML standard defines it.
#include "bondline/api/http_client.hpp"

namespace bondline::api {

std::vector<ServerSentEvent> ServerSentEventParser::feed(std::string_view chunk) {
  std::vector<ServerSentEvent> out;
  if (overflowed_) return out;
  for (const char c : chunk) {
    if (c == '\n' && last_was_cr_) {  // the second half of "\r\n"
      last_was_cr_ = false;
      continue;
    }
    last_was_cr_ = c == '\r';
    if (c == '\n' || c == '\r') {
      line(pending_, out);
      pending_.clear();
    } else {
      if (pending_.size() + current_.data.size() >= kMaximumEventBytes) {
        overflowed_ = true;
        pending_.clear();
        current_.data.clear();
        return out;
      }
      pending_.push_back(c);
    }
  }
  return out;
}

void ServerSentEventParser::line(std::string_view text, std::vector<ServerSentEvent>& out) {
  if (text.empty()) {  // dispatch
    if (has_data_) {
      ServerSentEvent event = current_;
      if (event.type.empty()) event.type = "message";
      out.push_back(std::move(event));
    }
    current_.type.clear();
    current_.data.clear();
    has_data_ = false;
    return;
  }
  if (text.front() == ':') return;  // a comment (heartbeat)
  const std::size_t colon = text.find(':');
  const std::string_view field = text.substr(0, colon);
  std::string_view value = colon == std::string_view::npos ? std::string_view() : text.substr(colon + 1);
  if (!value.empty() && value.front() == ' ') value.remove_prefix(1);
  if (field == "data") {
    if (has_data_) current_.data.push_back('\n');
    current_.data.append(value);
    has_data_ = true;
  } else if (field == "event") {
    current_.type = std::string(value);
  } else if (field == "id") {
    if (value.find('\0') == std::string_view::npos) current_.id = std::string(value);  // kept for later events
  }
  // "retry" and unknown fields are ignored.
}

}  // namespace bondline::api
