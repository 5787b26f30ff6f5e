// libFuzzer harness: a connection's bytes -> requests -> the router, as the
// server reads them (api/request_reader.hpp's replayConnection: Beast's parser
// within the limits, the framing rules, the router's early refusals, the body,
// the routes) over the tests' in-memory MissionService, which runs the real
// request validation and views. The first byte picks the configuration (a
// bearer token or none, protected reads, a small header limit); the rest is
// what the client sent. Besides the sanitizers' findings: every answer is a
// real status, never a 500 (a failure inside a route), and a JSON answer is
// JSON.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <string_view>

#include "bondline/api/request_reader.hpp"
#include "bondline/api/router.hpp"
#include "support/fake_mission_service.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace bondline;
  if (size == 0) return 0;
  const std::uint8_t configuration = data[0];
  const std::string_view bytes(reinterpret_cast<const char*>(data) + 1, size - 1);

  testing::FakeMissionService service;
  api::RouterOptions options;
  if (configuration & 1) options.bearer_token = "fuzz-token";
  options.protect_reads = (configuration & 2) != 0;
  options.openapi_document = "{}";
  options.metrics_page = [] { return std::string("# metrics\n"); };
  const api::Router router(service, options);
  api::ReadLimits limits;
  if (configuration & 4) limits = {256, 1024};
  const api::FramingPolicy policy{api::defaultAllowedHosts("127.0.0.1")};

  const api::ConnectionReplay replay = api::replayConnection(bytes, router, limits, policy);
  if (replay.unread_bytes > bytes.size()) std::abort();
  if (replay.refusal && !replay.closed) std::abort();  // a refusal closes the connection
  for (const api::HttpResponse& response : replay.responses) {
    if (response.status < 200 || response.status > 599 || response.status == 500) std::abort();
    if (response.content_type == "application/json" && !response.body.empty() &&
        !nlohmann::json::accept(response.body)) {
      std::abort();
    }
  }
  return 0;
}
