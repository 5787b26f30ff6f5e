// libFuzzer harness: the client's text/event-stream parser (http_client.hpp),
// which reads whatever a server (or something posing as one) sends. Besides
// the sanitizers' findings it checks the property a streaming parser owes its
// caller: the events do not depend on how the bytes were cut into reads.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>
#include <vector>

#include "bondline/api/http_client.hpp"

namespace {

using bondline::api::ServerSentEvent;
using bondline::api::ServerSentEventParser;

bool same(const std::vector<ServerSentEvent>& a, const std::vector<ServerSentEvent>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].id != b[i].id || a[i].type != b[i].type || a[i].data != b[i].data) return false;
  }
  return true;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  // The first byte picks where the stream is cut; the rest is the stream.
  const std::string_view stream(reinterpret_cast<const char*>(data) + 1, size - 1);
  const std::size_t cut = stream.empty() ? 0 : data[0] % (stream.size() + 1);

  ServerSentEventParser whole;
  const std::vector<ServerSentEvent> at_once = whole.feed(stream);

  ServerSentEventParser pieces;
  std::vector<ServerSentEvent> in_two = pieces.feed(stream.substr(0, cut));
  for (ServerSentEvent& event : pieces.feed(stream.substr(cut))) in_two.push_back(std::move(event));

  ServerSentEventParser bytewise;
  std::vector<ServerSentEvent> one_by_one;
  for (const char c : stream) {
    for (ServerSentEvent& event : bytewise.feed(std::string_view(&c, 1))) one_by_one.push_back(std::move(event));
  }
  if (!same(at_once, in_two) || !same(at_once, one_by_one)) std::abort();  // cut-dependent events
  for (const ServerSentEvent& event : at_once) {
    if (event.type.empty()) std::abort();  // an event always has a type ("message" by default)
  }
  return 0;
}
