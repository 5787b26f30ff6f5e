// GET /metrics of a real `bondline serve` (embedded world, loopback socket)
// read by the reference Prometheus parser while a mission goes through its
// cure to completion, and the same run's JSON log file read back line by line;
// and the server's own refusals before any route, counted by reason.
#include <gtest/gtest.h>

#include <algorithm>
#include <csignal>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <thread>

#include <unistd.h>

#include "apps/service/service_test_support.hpp"
#include "support/api_test_support.hpp"
#include "support/metrics_parser.hpp"

namespace bondline::testing {
namespace {

using nlohmann::json;

constexpr double kResinCure_s = 5.0;
constexpr double kCure_s = 10.0;            // the request's: 1 s of wall time at 10x, room for a dozen scrapes
constexpr double kForce_n = 5.0;            // missionRequest's force_n
constexpr double kForceMargin_n = 0.5;      // 10 %: the median of the hold's scrapes against the reference
constexpr double kMissionTimeout_s = 120.0;
constexpr double kExitTimeout_s = 10.0;
const std::vector<std::string> kPhases{"preflight", "spray", "detect", "approach", "contact", "cure", "detach"};
const std::vector<std::string> kVehicles{"manipulator", "sprayer"};

std::vector<std::string> linesOf(const std::string& path) {
  std::ifstream file(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(file, line);) lines.push_back(line);
  return lines;
}

class ServeMetricsTest : public ::testing::Test {
 protected:
  ServeMetricsTest() : directory_("serve-metrics") {
    scenario_ = writeShortCureScenario(directory_.path("short_cure.yaml"), kResinCure_s);
    journal_ = directory_.path("journal.sqlite");
    log_ = directory_.path("serve.log");
  }

  // One scrape: 200, the text format's content type, and a page the parser reads.
  ParsedMetrics scrape(const ServeProcess& serve) {
    ++scrapes_;
    const api::ClientResponse page = serve.get("/metrics");
    EXPECT_EQ(page.status, 200) << page.body;
    EXPECT_EQ(page.content_type, "text/plain; version=0.0.4; charset=utf-8");
    ParsedMetrics parsed = parseMetricsPage(page.body);
    EXPECT_TRUE(parsed.parsed) << parsed.error << "\n" << page.body;
    return parsed;
  }

  ScratchDirectory directory_;
  std::string scenario_;
  std::string journal_;
  std::string log_;
  int scrapes_ = 0;
};

TEST_F(ServeMetricsTest, GivenAMissionThroughItsCureThenTheParsedPageShowsItTheFleetTheRequestsAndTheJournal) {
  ServeProcess serve(journal_, {"--scenario", scenario_, "--rtf", "10", "--log-format", "json", "--log-level", "debug",
                                "--log-file", log_});
  ASSERT_TRUE(serve.ready()) << serve.failure();

  // Before any mission: every state at zero, the fleet alive with its battery.
  const ParsedMetrics idle = scrape(serve);
  ASSERT_TRUE(idle.parsed);
  for (const std::string state : {"queued", "cure/hold", "completed", "interrupted"}) {
    EXPECT_EQ(idle.value("bondline_missions", {{"state", state}}), 0.0) << state;
  }
  for (const std::string& vehicle : kVehicles) {
    EXPECT_EQ(idle.value("bondline_vehicle_health", {{"vehicle", vehicle}, {"health", "alive"}}), 1.0) << vehicle;
    EXPECT_EQ(idle.value("bondline_vehicle_health", {{"vehicle", vehicle}, {"health", "lost"}}), 0.0) << vehicle;
  }

  ASSERT_EQ(serve.post("/v1/missions", missionRequest("pier-m", kCure_s)).status, 201);
  const auto in_cure = [](const StreamedEvent& event) {
    return event.type == "mission.state" && event.data["data"].value("to", "") == "cure/hold";
  };
  const std::vector<StreamedEvent> before =
      serve.follow("/v1/missions/pier-m/events", std::nullopt, in_cure, kMissionTimeout_s);
  ASSERT_TRUE(!before.empty() && in_cure(before.back())) << serve.failure();

  // During the hold: the force along the site normal, its reference and its
  // error. Pages are fetched every 50 ms while the hold lasts and parsed
  // afterwards (a parser run costs a python start).
  std::vector<std::string> hold_pages;
  const std::string in_hold = "bondline_missions{state=\"cure/hold\"} 1\n";
  for (int i = 0; i < 400 && hold_pages.size() < 12; ++i) {
    const api::ClientResponse page = serve.get("/metrics");
    ++scrapes_;
    ASSERT_EQ(page.status, 200);
    if (page.body.find(in_hold) != std::string::npos) {
      hold_pages.push_back(page.body);
    } else if (!hold_pages.empty()) {
      break;  // the hold ended
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  std::vector<double> forces;
  for (const std::string& page : hold_pages) {
    const ParsedMetrics during = parseMetricsPage(page);
    ASSERT_TRUE(during.parsed) << during.error << "\n" << page;
    ASSERT_EQ(during.value("bondline_missions", {{"state", "cure/hold"}}), 1.0);
    const json labels = {{"mission", "pier-m"}, {"vehicle", "manipulator"}};
    const auto force = during.value("bondline_cure_force_newtons", labels);
    const auto reference = during.value("bondline_cure_force_reference_newtons", labels);
    const auto error = during.value("bondline_cure_force_error_newtons", labels);
    ASSERT_TRUE(force && reference && error) << "the cure's force series are missing";
    EXPECT_EQ(*reference, kForce_n);
    EXPECT_NEAR(*error, *force - kForce_n, 1e-9);
    forces.push_back(*force);
  }
  ASSERT_GE(forces.size(), 3u) << "too few scrapes inside the hold";
  std::sort(forces.begin(), forces.end());
  const double median = forces[forces.size() / 2];
  std::printf("cure force over %zu scrapes: median %.3f N (min %.3f, max %.3f) for %.1f N asked\n", forces.size(),
              median, forces.front(), forces.back(), kForce_n);
  EXPECT_NEAR(median, kForce_n, kForceMargin_n);

  bool finished = false;
  const json view = serve.waitForMission("pier-m", isFinished, kMissionTimeout_s, &finished);
  ASSERT_TRUE(finished) << describeMission(view);
  ASSERT_EQ(view.value("state", ""), "completed") << view.value("reason", "");

  const ParsedMetrics after = scrape(serve);
  ASSERT_TRUE(after.parsed);
  EXPECT_EQ(after.value("bondline_missions", {{"state", "completed"}}), 1.0);
  EXPECT_EQ(after.value("bondline_missions", {{"state", "cure/hold"}}), 0.0);
  EXPECT_TRUE(after.samples("bondline_cure_force_newtons").empty()) << "no cure, no cure force";
  // Each of the seven phases once, lasting what the mission's own timeline says.
  ASSERT_NE(after.family("bondline_mission_phase_duration_seconds"), nullptr);
  EXPECT_EQ((*after.family("bondline_mission_phase_duration_seconds"))["type"], "histogram");
  for (const json& phase : view["phases"]) {
    const std::string name = phase.value("name", "");
    const double length = phase["end_s"].get<double>() - phase["start_s"].get<double>();
    EXPECT_EQ(after.value("bondline_mission_phase_duration_seconds_count", {{"phase", name}}), 1.0) << name;
    const auto sum = after.value("bondline_mission_phase_duration_seconds_sum", {{"phase", name}});
    ASSERT_TRUE(sum) << name;
    EXPECT_NEAR(*sum, length, 1e-9) << name;
  }
  EXPECT_EQ(view["phases"].size(), kPhases.size());
  EXPECT_GE(*after.value("bondline_mission_phase_duration_seconds_sum", {{"phase", "cure"}}), kCure_s - 0.05);

  // The batteries: what the vehicles report, drained by the flight.
  const json fleet = serve.getJson("/v1/fleet");
  ASSERT_TRUE(fleet.is_object());
  for (const std::string& vehicle : kVehicles) {
    const auto charge = after.value("bondline_vehicle_battery_state_of_charge_ratio", {{"vehicle", vehicle}});
    const auto flight_left = after.value("bondline_vehicle_flight_time_remaining_seconds", {{"vehicle", vehicle}});
    ASSERT_TRUE(charge && flight_left) << vehicle;
    EXPECT_GT(*charge, 0.0) << vehicle;
    EXPECT_LT(*charge, 1.0) << vehicle << " flew: its charge went down";
    EXPECT_GT(*flight_left, 0.0) << vehicle;
    EXPECT_EQ(after.value("bondline_vehicle_health", {{"vehicle", vehicle}, {"health", "alive"}}), 1.0) << vehicle;
  }

  // Requests by route template and status, with their latency.
  EXPECT_EQ(after.value("bondline_http_requests_total", {{"method", "POST"}, {"route", "/v1/missions"}, {"status", "201"}}),
            1.0);
  EXPECT_GE(after.value("bondline_http_requests_total",
                        {{"method", "GET"}, {"route", "/v1/missions/{id}"}, {"status", "200"}})
                .value_or(0.0),
            1.0);
  // This scrape counts once it is answered: the page shows the ones before it.
  EXPECT_EQ(after.value("bondline_http_request_duration_seconds_count", {{"method", "GET"}, {"route", "/metrics"}}),
            scrapes_ - 1.0);
  EXPECT_TRUE(after.samples("bondline_http_requests_total").size() >= 3u);
  for (const json& sample : after.samples("bondline_http_requests_total")) {
    EXPECT_EQ(sample["labels"]["route"].get<std::string>().find("pier-m"), std::string::npos)
        << "a route label is a template, never a path";
  }

  // The journal: every commit timed, all stored.
  const auto stored = after.value("bondline_journal_commits_total", {{"result", "stored"}});
  ASSERT_TRUE(stored);
  EXPECT_GT(*stored, 5.0) << "submission, transitions, progress, result";
  EXPECT_EQ(after.value("bondline_journal_commit_duration_seconds_count"), *stored);
  EXPECT_GT(*after.value("bondline_journal_commit_duration_seconds_sum"), 0.0);

  // The world ran at the 10x it was asked for, or slower when the machine
  // cannot keep up. Over one window (>= 1 s of wall time) the pacer may catch
  // up at most its 1 s of lag (runner/run_loop.hpp): never above 10 x (1 + 1).
  const auto factor = after.value("bondline_simulation_real_time_factor");
  ASSERT_TRUE(factor);
  std::printf("real-time factor %.2f, %g journal commits, %d scrapes\n", *factor, *stored, scrapes_);
  EXPECT_GT(*factor, 2.0);
  EXPECT_LE(*factor, 20.0);
  EXPECT_GT(after.value("bondline_mission_time_seconds").value_or(0.0), 0.0);

  serve.process().sendSignal(SIGTERM);
  ASSERT_TRUE(serve.process().waitForExit(kExitTimeout_s));
  EXPECT_TRUE(serve.process().exitedWith(0)) << serve.process().describeExit();

  // The log file: one JSON object per line, with the fields, the mission and the vehicles named.
  const std::vector<std::string> lines = linesOf(log_);
  ASSERT_FALSE(lines.empty());
  const std::regex iso_utc(R"(\d{4}-\d\d-\d\dT\d\d:\d\d:\d\d\.\d{3}Z)");
  std::set<std::string> components;
  std::set<std::string> vehicles;
  std::size_t mission_lines = 0;
  for (const std::string& text : lines) {
    const json line = json::parse(text, nullptr, false);
    ASSERT_TRUE(line.is_object()) << text;
    for (const char* field : {"time", "level", "component", "message"}) {
      ASSERT_TRUE(line.contains(field) && line[field].is_string()) << text;
    }
    EXPECT_TRUE(std::regex_match(line["time"].get<std::string>(), iso_utc)) << text;
    components.insert(line["component"].get<std::string>());
    if (line.contains("vehicle")) vehicles.insert(line["vehicle"].get<std::string>());
    if (line.value("mission", "") == "pier-m") ++mission_lines;
  }
  for (const std::string component : {"orchestrator", "bus", "api", "service", "agents", "cli"}) {
    EXPECT_TRUE(components.contains(component)) << component;
  }
  EXPECT_GE(mission_lines, kPhases.size()) << "a line per transition at least, naming the mission";
  EXPECT_EQ(vehicles, std::set<std::string>(kVehicles.begin(), kVehicles.end()));
  std::printf("%zu log lines, %zu naming the mission\n", lines.size(), mission_lines);
}

// One request from `source` (a loopback address) on a new connection; the raw answer.
std::string exchangeFrom(std::uint16_t port, const std::string& source, const std::string& request) {
  const int socket = connectLoopbackFrom(port, source);
  if (socket < 0) return {};
  sendAll(socket, request);
  const std::string answer = readUntilClosed(socket, std::chrono::milliseconds(3000));
  ::close(socket);
  return answer;
}

TEST_F(ServeMetricsTest, RefusalsBeforeAnyRouteAreCountedByReasonAndStatus) {
  // Two connections per source address and no reserve: a third from one address is refused at accept.
  ServeProcess serve(journal_, {"--scenario", scenario_, "--rtf", "0", "--max-connections-per-client", "2",
                                "--reserved-connections", "0"});
  ASSERT_TRUE(serve.ready()) << serve.failure();
  struct Refused {
    std::string bytes;
    std::string reason;
    int status;
  };
  const std::vector<Refused> refused{
      {"GET /v1/health HTTP/1.1\r\n\r\n", "host_missing", 400},
      {"GET /v1/health HTTP/1.1\r\nHost: rebound.example\r\n\r\n", "host_not_allowed", 421},
      {"GET /v1/health HTTP/1.1\r\nHost: 127.0.0.1\r\nX-Pad: " + std::string(12 * 1024, 'a') + "\r\n\r\n",
       "header_too_large", 431},
      {"POST /v1/missions HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: application/json\r\n"
       "Transfer-Encoding: gzip, chunked\r\n\r\n0\r\n\r\n",
       "transfer_coding_unsupported", 501},
      {"HELLO THERE\r\n\r\n", "malformed", 400},
  };
  // Each from an address of its own, so that none waits for another's connection to go.
  int source = 10;
  for (const Refused& request : refused) {
    const std::string answer = exchangeFrom(serve.port(), "127.0.0." + std::to_string(source++), request.bytes);
    EXPECT_EQ(statusOf(answer), request.status) << request.reason << "\n" << answer;
  }
  std::vector<int> held;
  for (int i = 0; i < 2; ++i) held.push_back(connectLoopbackFrom(serve.port(), "127.0.0.9"));
  const std::string busy = exchangeFrom(serve.port(), "127.0.0.9", "GET /v1/health HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n");
  EXPECT_EQ(statusOf(busy), 503) << busy;
  for (const int socket : held) ::close(socket);

  const ParsedMetrics page = scrape(serve);
  ASSERT_TRUE(page.parsed);
  // The reference parser names a counter's family without "_total".
  ASSERT_NE(page.family("bondline_http_refusals"), nullptr);
  EXPECT_EQ((*page.family("bondline_http_refusals"))["type"], "counter");
  for (const Refused& request : refused) {
    EXPECT_EQ(page.value("bondline_http_refusals_total",
                         {{"reason", request.reason}, {"status", std::to_string(request.status)}}),
              1.0)
        << request.reason;
  }
  EXPECT_EQ(page.value("bondline_http_refusals_total", {{"reason", "connection_limit"}, {"status", "503"}}), 1.0);
  EXPECT_EQ(page.samples("bondline_http_refusals_total").size(), refused.size() + 1) << "nothing else refused";
}

}  // namespace
}  // namespace bondline::testing
