#include "mission_command.hpp"

#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <thread>

#include "bondline/api/http_client.hpp"

namespace bondline::apps {
namespace {

using nlohmann::json;

constexpr int kExitDone = 0;
constexpr int kExitRefused = 1;
constexpr int kExitBadInput = 2;
constexpr int kExitUnreachable = 3;

std::string environment(const char* name, const std::string& fallback) {
  const char* value = std::getenv(name);
  return value && *value ? std::string(value) : fallback;
}

std::string number(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", value);
  return text;
}

std::string siteText(const json& site) {
  if (site.is_string()) return site.get<std::string>();
  if (!site.is_object()) return "?";
  if (site.contains("name") && site["name"].is_string()) return site["name"].get<std::string>();
  return "point " + site.value("point", json::array()).dump();
}

// One line per event, with the mission time; cure progress as remaining and percent.
std::string describeEvent(const json& event) {
  char stamp[32];
  std::snprintf(stamp, sizeof stamp, "[%8.1f s] ", event.value("time_s", 0.0));
  const std::string mission = event.value("mission_id", "");
  const std::string type = event.value("type", "");
  const json data = event.value("data", json::object());
  std::string text = stamp + (mission.empty() ? std::string("service") : mission) + " ";
  if (type == "mission.submitted") {
    const json request = data.value("request", json::object());
    return text + "submitted (site " + siteText(request.value("site", json())) + ", force " +
           number(request.value("force_n", 0.0)) + " N, cure " + number(request.value("cure_s", 0.0)) + " s)";
  }
  if (type == "mission.state") return text + data.value("from", "") + " -> " + data.value("to", "");
  if (type == "mission.progress") {
    const double cure = data.value("cure_s", 0.0);
    const double remaining = data.value("cure_remaining_s", 0.0);
    const int percent = cure > 0.0 ? static_cast<int>(std::lround(100.0 * (1.0 - remaining / cure))) : 0;
    return text + data.value("state", "") + ": cure " + number(std::round(remaining * 10.0) / 10.0) + " s of " +
           number(cure) + " s left (" + std::to_string(percent) + " % done)";
  }
  if (type == "mission.command") {
    return text + data.value("command", "") +
           (data.contains("reason") ? " (" + data.value("reason", "") + ")" : std::string());
  }
  if (type == "mission.finished" || type == "mission.interrupted") {
    const std::string outcome = type == "mission.interrupted" ? "interrupted" : data.value("outcome", "");
    const std::string reason = data.value("reason", "");
    return text + outcome + (reason.empty() ? "" : ": " + reason);
  }
  return text + type + " " + data.dump();
}

}  // namespace

struct MissionCommands::State {
  CLI::App* group = nullptr;
  CLI::App* submit = nullptr;
  CLI::App* get = nullptr;
  CLI::App* list = nullptr;
  CLI::App* pause = nullptr;
  CLI::App* resume = nullptr;
  CLI::App* abort = nullptr;
  CLI::App* requeue = nullptr;
  CLI::App* watch = nullptr;

  std::string server = environment("BONDLINE_SERVER", "http://127.0.0.1:8080");
  std::string token = environment("BONDLINE_TOKEN", "");
  double timeout_s = 10.0;
  bool raw_json = false;

  std::string id;
  std::string file;
  std::string site;
  std::vector<double> point;
  std::vector<double> normal;
  std::optional<double> force_n, cure_s, worklife_s, spray_duration_s;
  std::optional<double> spray_standoff_m, detect_standoff_m, approach_speed_mps;
  std::string sensor, sprayer, manipulator;
  std::string state_filter;
  std::string reason;
  std::string new_id;
  std::optional<std::uint64_t> after;
  double idle_s = 60.0;

  int run() const;
  int failure(const api::ClientResponse& response) const;
  int print(const api::ClientResponse& response, int expected_status) const;
  std::optional<json> submitBody() const;
  int watchEvents(const api::HttpClient& client) const;
};

MissionCommands::MissionCommands(CLI::App& app) : state_(std::make_unique<State>()) {
  State& s = *state_;
  s.group = app.add_subcommand("mission", "Missions on a running `bondline serve` (HTTP client)");
  s.group->require_subcommand(1);
  s.group->add_option("--server", s.server, "Server address (default $BONDLINE_SERVER or http://127.0.0.1:8080)");
  s.group->add_option("--token", s.token, "Bearer token for submit/pause/resume/abort/requeue (default $BONDLINE_TOKEN)");
  s.group->add_option("--timeout", s.timeout_s, "Seconds to wait for each answer")->check(CLI::Range(0.1, 3600.0));
  s.group->add_flag("--json", s.raw_json, "Print the server's JSON as it came");

  s.submit = s.group->add_subcommand("submit", "Submit a sensor-mount mission");
  s.submit->add_option("--file", s.file, "A JSON request body; the flags below override its fields");
  s.submit->add_option("--site", s.site, "A named site of the world");
  s.submit->add_option("--point", s.point, "Or a surface point x,y,z (m, world)")->delimiter(',')->expected(3);
  s.submit->add_option("--normal", s.normal, "with its outward normal x,y,z")->delimiter(',')->expected(3);
  s.submit->add_option("--force", s.force_n, "Pressing force, N (0.1 to 50)");
  s.submit->add_option("--cure", s.cure_s, "Cure time, s (1 to 3600)");
  s.submit->add_option("--worklife", s.worklife_s, "Resin worklife, s: contact must start within it");
  s.submit->add_option("--sensor", s.sensor, "Sensor type");
  s.submit->add_option("--id", s.id, "Mission id (default: the server names it)");
  s.submit->add_option("--spray-duration", s.spray_duration_s, "Spray time, s");
  s.submit->add_option("--sprayer", s.sprayer, "Sprayer vehicle id (default: the server's)");
  s.submit->add_option("--manipulator", s.manipulator, "Manipulator vehicle id (default: the server's)");
  s.submit->add_option("--spray-standoff", s.spray_standoff_m, "Hint: nozzle distance from the surface, m");
  s.submit->add_option("--detect-standoff", s.detect_standoff_m, "Hint: camera distance while searching, m");
  s.submit->add_option("--approach-speed", s.approach_speed_mps, "Hint: approach speed, m/s");

  s.get = s.group->add_subcommand("get", "Show one mission: state, cure progress, phases, results");
  s.list = s.group->add_subcommand("list", "List missions");
  s.list->add_option("--state", s.state_filter, "queued, running, paused, finished, an outcome or a phase");
  s.pause = s.group->add_subcommand("pause", "Pause a mission (it resumes in the exact step)");
  s.resume = s.group->add_subcommand("resume", "Resume a paused mission");
  s.abort = s.group->add_subcommand("abort", "Abort a mission; the vehicles are made safe");
  s.abort->add_option("--reason", s.reason, "Why (kept in the mission's record)");
  s.requeue = s.group->add_subcommand("requeue", "Queue an interrupted mission again (its site, vehicles, force, cure)");
  s.requeue->add_option("--id", s.new_id, "The new mission's id (default: ID-r1, -r2, ...)");
  for (CLI::App* command : {s.get, s.pause, s.resume, s.abort, s.requeue}) {
    command->add_option("id", s.id, "Mission id")->required();
  }
  s.watch = s.group->add_subcommand("watch", "Follow a mission's events (or every mission's) as they happen");
  s.watch->add_option("id", s.id, "Mission id (default: every mission; runs until interrupted)");
  s.watch->add_option("--after", s.after, "Start after this event id");
  s.watch->add_option("--idle", s.idle_s, "Give up after this many seconds without a word from the server")
      ->check(CLI::Range(0.5, 86400.0));
}

MissionCommands::~MissionCommands() = default;

bool MissionCommands::selected() const { return state_->group->parsed(); }
int MissionCommands::run() const { return state_->run(); }

int MissionCommands::State::failure(const api::ClientResponse& response) const {
  if (response.status == 0) {
    std::cerr << "error: " << server << ": " << response.error << "\n";
    return kExitUnreachable;
  }
  const json body = json::parse(response.body, nullptr, false);
  std::cerr << "error: " << response.status << " " << (body.is_object() ? body.value("error", "") : "") << ": "
            << (body.is_object() ? body.value("message", "") : response.body) << "\n";
  if (body.is_object() && body.contains("fields")) {
    for (const json& field : body["fields"]) {
      std::cerr << "  " << field.value("field", "") << ": " << field.value("reason", "") << "\n";
    }
  }
  const int status = response.status;
  return status == 400 || status == 401 || status == 413 || status == 415 ? kExitBadInput : kExitRefused;
}

int MissionCommands::State::print(const api::ClientResponse& response, int expected_status) const {
  if (response.status != expected_status) return failure(response);
  const json body = json::parse(response.body, nullptr, false);
  if (raw_json || !body.is_object()) {
    std::cout << response.body << "\n";
    return kExitDone;
  }
  if (body.contains("missions")) {
    std::printf("%-16s %-18s %-12s %-16s %s\n", "id", "state", "outcome", "site", "cure left");
    for (const json& mission : body["missions"]) {
      std::printf("%-16s %-18s %-12s %-16s %.1f s\n", mission.value("id", "").c_str(),
                  mission.value("state", "").c_str(), mission.value("outcome", "").c_str(),
                  siteText(mission.value("site", json())).c_str(), mission.value("cure_remaining_s", 0.0));
    }
    return kExitDone;
  }
  const json progress = body.value("progress", json::object());
  std::printf("%s: %s (%s)%s\n", body.value("id", "").c_str(), body.value("state", "").c_str(),
              body.value("outcome", "").c_str(),
              body.value("reason", "").empty() ? "" : (": " + body.value("reason", "")).c_str());
  std::printf("  site %s, force %s N, cure %s s: %s s left\n",
              siteText(body.value("request", json::object()).value("site", json())).c_str(),
              number(body.value("request", json::object()).value("force_n", 0.0)).c_str(),
              number(progress.value("cure_s", 0.0)).c_str(), number(progress.value("cure_remaining_s", 0.0)).c_str());
  for (const json& phase : body.value("phases", json::array())) {
    const std::string end = phase.contains("end_s") && phase["end_s"].is_number() ? number(phase["end_s"]) : "...";
    std::printf("  %-10s %8s s -> %s s\n", phase.value("name", "").c_str(), number(phase.value("start_s", 0.0)).c_str(),
                end.c_str());
  }
  return kExitDone;
}

std::optional<json> MissionCommands::State::submitBody() const {
  json body = json::object();
  if (!file.empty()) {
    std::ifstream in(file);
    if (!in) {
      std::cerr << "error: --file " << file << ": cannot read it\n";
      return std::nullopt;
    }
    std::stringstream text;
    text << in.rdbuf();
    body = json::parse(text.str(), nullptr, false);
    if (body.is_discarded() || !body.is_object()) {
      std::cerr << "error: --file " << file << ": not a JSON object\n";
      return std::nullopt;
    }
  }
  if (!site.empty() && !point.empty()) {
    std::cerr << "error: --site and --point: give one of them\n";
    return std::nullopt;
  }
  if (point.empty() != normal.empty()) {
    std::cerr << "error: --point and --normal go together\n";
    return std::nullopt;
  }
  if (!site.empty()) body["site"] = site;
  if (!point.empty()) body["site"] = {{"point", point}, {"normal", normal}};
  const auto put = [&](const char* key, const auto& value) {
    if (value) body[key] = *value;
  };
  put("force_n", force_n);
  put("cure_s", cure_s);
  put("worklife_s", worklife_s);
  put("spray_duration_s", spray_duration_s);
  if (!sensor.empty()) body["sensor"] = sensor;
  if (!id.empty()) body["id"] = id;
  if (!sprayer.empty()) body["sprayer"] = sprayer;
  if (!manipulator.empty()) body["manipulator"] = manipulator;
  json hints = body.value("hints", json::object());
  if (spray_standoff_m) hints["spray_standoff_m"] = *spray_standoff_m;
  if (detect_standoff_m) hints["detect_standoff_m"] = *detect_standoff_m;
  if (approach_speed_mps) hints["approach_speed_mps"] = *approach_speed_mps;
  if (!hints.empty()) body["hints"] = hints;
  return body;
}

int MissionCommands::State::watchEvents(const api::HttpClient& client) const {
  const std::string target = id.empty() ? "/v1/events" : "/v1/missions/" + id + "/events";
  std::optional<std::string> last = after ? std::optional(std::to_string(*after)) : std::nullopt;
  for (int attempt = 0; attempt < 5; ++attempt) {
    const api::StreamOutcome outcome = client.streamEvents(
        target, last,
        [&](const api::ServerSentEvent& event) {
          const json data = json::parse(event.data, nullptr, false);
          std::cout << (raw_json || data.is_discarded() ? event.data : describeEvent(data)) << std::endl;
          return true;
        },
        std::chrono::milliseconds(static_cast<long>(idle_s * 1000.0)));
    if (outcome.status != 0 && outcome.status != 200) {
      api::ClientResponse response;
      response.status = outcome.status;
      response.body = outcome.body;
      return failure(response);
    }
    if (!outcome.last_event_id.empty()) last = outcome.last_event_id;
    if (outcome.ended_by_server && !id.empty()) {
      const api::ClientResponse mission = client.request("GET", "/v1/missions/" + id);
      if (mission.status != 200) return failure(mission);
      const json body = json::parse(mission.body, nullptr, false);
      const std::string result = body.is_object() ? body.value("outcome", "") : "";
      if (result != "in_progress") return result == "completed" ? kExitDone : kExitRefused;
    }
    if (outcome.status == 0 && attempt == 4) {
      api::ClientResponse response;
      response.error = outcome.error;
      return failure(response);
    }
    // The stream broke (or the server restarted): resume after the last event seen.
    std::cerr << "watch: " << (outcome.error.empty() ? "the stream closed" : outcome.error) << "; resuming\n";
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
  }
  std::cerr << "error: " << server << ": the event stream keeps breaking\n";
  return kExitUnreachable;
}

int MissionCommands::State::run() const {
  api::ClientOptions options;
  if (const auto parsed = api::parseServerAddress(server, options); !parsed) {
    std::cerr << "error: " << parsed.message() << "\n";
    return kExitBadInput;
  }
  options.bearer_token = token;
  options.timeout = std::chrono::milliseconds(static_cast<long>(timeout_s * 1000.0));
  const api::HttpClient client(options);
  const std::string mission = "/v1/missions/" + id;
  if (submit->parsed()) {
    const std::optional<json> body = submitBody();
    if (!body) return kExitBadInput;
    return print(client.request("POST", "/v1/missions", body->dump()), 201);
  }
  if (get->parsed()) return print(client.request("GET", mission), 200);
  if (list->parsed()) {
    return print(client.request("GET", state_filter.empty() ? "/v1/missions" : "/v1/missions?state=" + state_filter),
                 200);
  }
  if (pause->parsed()) return print(client.request("POST", mission + "/pause"), 200);
  if (resume->parsed()) return print(client.request("POST", mission + "/resume"), 200);
  if (abort->parsed()) {
    const std::string body = reason.empty() ? std::string() : json{{"reason", reason}}.dump();
    return print(client.request("POST", mission + "/abort", body), 200);
  }
  if (requeue->parsed()) {
    const std::string body = new_id.empty() ? std::string() : json{{"id", new_id}}.dump();
    return print(client.request("POST", mission + "/requeue", body), 201);
  }
  if (watch->parsed()) return watchEvents(client);
  return kExitBadInput;
}

}  // namespace bondline::apps
