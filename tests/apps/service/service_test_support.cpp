#include "apps/service/service_test_support.hpp"

#include <algorithm>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "bondline/bus/domain_claim.hpp"

namespace bondline::testing {

using nlohmann::json;

double secondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

bool pollFor(const std::function<bool()>& done, double timeout_s, std::chrono::milliseconds period) {
  const auto start = std::chrono::steady_clock::now();
  while (secondsSince(start) < timeout_s) {
    if (done()) return true;
    std::this_thread::sleep_for(period);
  }
  return done();
}

std::uint32_t claimTestDomain() {
  static const std::optional<bus::DomainClaim> claim =
      bus::DomainClaim::claim(bus::kPrivateDomainFirst, bus::kPrivateDomainCount);
  if (!claim) throw std::runtime_error("no free DDS test domain id in 100..229");
  return claim->id();
}

std::string writeShortCureScenario(const std::string& path, double cure_s) {
  std::ifstream source(std::string(BONDLINE_SOURCE_DIR) + "/configs/scenarios/bridge_mission.yaml");
  std::stringstream buffer;
  buffer << source.rdbuf();
  std::string text = buffer.str();
  // The resin's cure (world.bond.cure_s) and the scenario's own mission.
  const std::string from = "cure_s: 300";
  std::ostringstream replacement;
  replacement << "cure_s: " << cure_s;
  std::size_t replaced = 0;
  for (std::size_t at; (at = text.find(from)) != std::string::npos; ++replaced) {
    text.replace(at, from.size(), replacement.str());
  }
  if (replaced == 0) throw std::runtime_error("bridge_mission.yaml has no 'cure_s: 300' any more");
  std::ofstream(path) << text;
  return path;
}

json missionRequest(const std::string& id, double cure_s, const std::string& site) {
  return {{"id", id},        {"site", site},        {"force_n", 5.0}, {"cure_s", cure_s},
          {"worklife_s", 600.0}, {"sensor", "accelerometer"}};
}

ServeProcess::ServeProcess(const std::string& journal, const std::vector<std::string>& extra_arguments) {
  std::vector<std::string> arguments{"serve", "--listen", "127.0.0.1:0", "--journal", journal};
  arguments.insert(arguments.end(), extra_arguments.begin(), extra_arguments.end());
  process_ = std::make_unique<BondlineProcess>("serve", arguments);
  const std::string prefix = "bondline serve: listening on 127.0.0.1:";
  const auto start = std::chrono::steady_clock::now();
  const auto line = process_->waitForLine(prefix, kStartTimeout_s);
  if (!line) {
    failure_ = "no '" + prefix + "PORT' line within " + std::to_string(kStartTimeout_s) + " s (" +
               (process_->running() ? "still running" : process_->describeExit()) + ")";
    return;
  }
  try {
    const int port = std::stoi(line->substr(prefix.size()));
    if (port <= 0 || port > 65535) throw std::out_of_range("port");
    port_ = static_cast<std::uint16_t>(port);
  } catch (const std::exception&) {
    failure_ = "unreadable port in '" + *line + "'";
    return;
  }
  const double left_s = std::max(1.0, kStartTimeout_s - secondsSince(start));
  ready_ = pollFor([&] { return get("/v1/health").status == 200; }, left_s, std::chrono::milliseconds(50));
  if (!ready_) failure_ = "GET /v1/health never answered 200";
}

std::string ServeProcess::failure() const {
  return failure_ + "\n--- serve stdout ---\n" + process_->stdoutText() + "\n--- serve stderr (" +
         process_->stderrPath() + ") ---\n" + process_->stderrText();
}

api::HttpClient ServeProcess::client(std::chrono::milliseconds timeout) const {
  api::ClientOptions options;
  options.host = "127.0.0.1";
  options.port = port_;
  options.timeout = timeout;
  return api::HttpClient(options);
}

api::ClientResponse ServeProcess::get(const std::string& target) const { return client().request("GET", target); }

api::ClientResponse ServeProcess::post(const std::string& target, const json& body) const {
  return client().request("POST", target, body.dump());
}

json ServeProcess::getJson(const std::string& target) const {
  const api::ClientResponse response = get(target);
  if (response.status != 200) return nullptr;
  return json::parse(response.body, nullptr, false);
}

json ServeProcess::waitForMission(const std::string& mission_id, const std::function<bool(const json&)>& done,
                                  double timeout_s, bool* reached) const {
  json last = nullptr;
  const bool held = pollFor(
      [&] {
        json view = getJson("/v1/missions/" + mission_id);
        if (view.is_null() || view.is_discarded()) return false;
        last = std::move(view);
        return done(last);
      },
      timeout_s, std::chrono::milliseconds(25));
  if (reached) *reached = held;
  return last;
}

std::vector<StreamedEvent> ServeProcess::follow(const std::string& target, std::optional<std::uint64_t> last_event_id,
                                                const std::function<bool(const StreamedEvent&)>& stop,
                                                double timeout_s, api::StreamOutcome* outcome) const {
  // The server sends a keep-alive every 15 s; an idle bound under that, and a
  // reconnect with Last-Event-ID after it, keep the whole wait bounded.
  constexpr double kIdle_s = 5.0;
  std::vector<StreamedEvent> events;
  const auto start = std::chrono::steady_clock::now();
  bool stopped = false;
  api::StreamOutcome last;
  while (!stopped && secondsSince(start) < timeout_s) {
    const std::optional<std::string> resume =
        last_event_id ? std::optional<std::string>(std::to_string(*last_event_id)) : std::nullopt;
    const double idle_s = std::max(0.1, std::min(kIdle_s, timeout_s - secondsSince(start)));
    last = client().streamEvents(
        target, resume,
        [&](const api::ServerSentEvent& event) {
          StreamedEvent streamed;
          try {
            streamed.id = std::stoull(event.id);
          } catch (const std::exception&) {
            streamed.id = 0;
          }
          streamed.type = event.type;
          streamed.data = json::parse(event.data, nullptr, false);
          last_event_id = streamed.id;
          events.push_back(streamed);
          if (stop(events.back())) stopped = true;
          return !stopped && secondsSince(start) < timeout_s;
        },
        std::chrono::milliseconds(static_cast<int>(idle_s * 1000.0)));
    if (last.ended_by_server || last.status != 200) break;
  }
  if (outcome) *outcome = last;
  return events;
}

bool bothVehiclesAlive(const ServeProcess& serve) {
  const json health = serve.getJson("/v1/health");
  return health.is_object() && health["vehicles"].value("alive", 0) == 2;
}

std::string describeMission(const json& view) {
  if (!view.is_object()) return "(no mission view)";
  std::string text = "state " + view.value("state", std::string("?")) + ", outcome " +
                     view.value("outcome", std::string("?")) + ", reason '" + view.value("reason", std::string()) +
                     "', phases:";
  for (const json& phase : view.value("phases", json::array())) text += " " + phase.value("name", std::string("?"));
  return text;
}

bool isFinished(const json& view) {
  return view.is_object() && view.value("outcome", std::string("in_progress")) != "in_progress";
}

}  // namespace bondline::testing
