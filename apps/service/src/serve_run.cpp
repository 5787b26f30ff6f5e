// runServe: the command around a ServeSession, its HTTP server and the signals.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>

#include "bondline/service/serve.hpp"

namespace bondline::service {
namespace {

// SIGINT/SIGTERM before the HTTP server takes them over (during discovery, the
// journal's reconciliation) and after it let go: a clean stop all the same.
volatile std::sig_atomic_t g_stop_signal = 0;

extern "C" void onStopSignal(int) { g_stop_signal = 1; }

void catchStopSignals() {
  struct sigaction action {};
  action.sa_handler = onStopSignal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

// Whether `address:port` can be bound now, so that a port in use is bad input
// found before the world is built and the journal opened (the server binds it
// for real afterwards; a race with another process is reported then).
std::string bindProblem(const api::ServerOptions& server) {
  if (server.port == 0) return {};
  sockaddr_storage storage{};
  socklen_t length = 0;
  int family = AF_INET;
  auto* v4 = reinterpret_cast<sockaddr_in*>(&storage);
  auto* v6 = reinterpret_cast<sockaddr_in6*>(&storage);
  if (inet_pton(AF_INET, server.address.c_str(), &v4->sin_addr) == 1) {
    v4->sin_family = AF_INET;
    v4->sin_port = htons(server.port);
    length = sizeof(sockaddr_in);
  } else if (inet_pton(AF_INET6, server.address.c_str(), &v6->sin6_addr) == 1) {
    family = AF_INET6;
    v6->sin6_family = AF_INET6;
    v6->sin6_port = htons(server.port);
    length = sizeof(sockaddr_in6);
  } else {
    return {};  // the server says what is wrong with it
  }
  const int probe = socket(family, SOCK_STREAM, 0);
  if (probe < 0) return {};
  const int yes = 1;
  setsockopt(probe, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
  std::string problem;
  if (bind(probe, reinterpret_cast<sockaddr*>(&storage), length) != 0) {
    problem = "--listen " + server.address + ":" + std::to_string(server.port) + ": cannot bind: " + std::strerror(errno);
  }
  close(probe);
  return problem;
}

std::string joined(const std::vector<std::string>& ids) {
  std::string text;
  for (const std::string& id : ids) text += (text.empty() ? "" : ", ") + id;
  return text;
}

void describeStart(const ServeOptions& options, const ServeSession& session) {
  const StartupSummary& summary = session.startup();
  std::fprintf(stderr, "bondline serve: scenario %s, %zu vehicles (%s) on DDS domain %u; journal %s: %zu missions, "
               "last event %llu, mission time from %.1f s\n",
               options.scenario.name.c_str(), summary.vehicles,
               options.external_agents ? "external agents" : "embedded world", summary.domain_id,
               options.journal_path.c_str(), summary.journaled_missions,
               static_cast<unsigned long long>(summary.last_event_id), summary.mission_time_s);
  if (!summary.reattached.empty()) std::fprintf(stderr, "  re-attached: %s\n", joined(summary.reattached).c_str());
  if (!summary.interrupted.empty()) std::fprintf(stderr, "  interrupted: %s\n", joined(summary.interrupted).c_str());
  if (!summary.requeued.empty()) std::fprintf(stderr, "  queued again: %s\n", joined(summary.requeued).c_str());
  for (const std::string& warning : summary.warnings) std::fprintf(stderr, "  warning: %s\n", warning.c_str());
}

}  // namespace

int runServe(const ServeOptions& options, const api::ServerOptions& server) {
  g_stop_signal = 0;
  catchStopSignals();
  if (const std::string problem = bindProblem(server); !problem.empty()) {
    std::fprintf(stderr, "error: %s; nothing was started\n", problem.c_str());
    return 2;
  }
  ServeSession::Start started = ServeSession::start(options, [] { return g_stop_signal != 0; });
  if (!started.session) {
    if (g_stop_signal) return 0;
    std::fprintf(stderr, "error: %s; nothing was started\n", started.error.c_str());
    return started.exit_code;
  }
  ServeSession& session = *started.session;
  describeStart(options, session);
  api::ServerOptions served_options = server;
  served_options.metrics_page = [&session] { return session.metricsPage(); };
  served_options.on_request = [&session](const api::RequestRecord& record) { session.onRequest(record); };
  served_options.on_refusal = [&session](const api::RefusalRecord& refusal) {
    session.onRefusal(refusal.reason, refusal.status);
  };
  const int served = api::runService(
      session.service(), served_options,
      [&](std::uint16_t port) {
        std::printf("bondline serve: listening on %s:%u\n", server.address.c_str(), static_cast<unsigned>(port));
        std::fflush(stdout);
      },
      [&] { return g_stop_signal == 0 && session.running(); },
      [](const std::string& reason) { std::fprintf(stderr, "error: %s\n", reason.c_str()); });
  catchStopSignals();
  session.stop();
  if (!session.running()) {
    std::fprintf(stderr, "error: %s\n", session.failure().c_str());
    return 1;
  }
  return served;
}

}  // namespace bondline::service
