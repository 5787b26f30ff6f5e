// The `bondline serve` command as a process (a smoke test of the CLI contract;
// the full end-to-end runs are tests of their own): the one stdout line, health
// 200 once the embedded fleet is connected, SIGTERM -> exit 0, bad input ->
// exit 2 with the flag named and nothing created.
#include <gmock/gmock.h>
#include <arpa/inet.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <thread>

#include "bondline/api/http_client.hpp"
#include "bondline/core/clock.hpp"
#include "support/child_process.hpp"
#include "support/scratch_directory.hpp"

namespace bondline::testing {
namespace {

using ::testing::HasSubstr;
using ::testing::MatchesRegex;
namespace fs = std::filesystem;

constexpr double kLineTimeout_s = 60.0;  // process start, scenario load, world build
constexpr double kExitTimeout_s = 30.0;

TEST(ServeCliTest, GivenAFreePortThenItPrintsOneLineServesHealthAndStopsCleanlyOnSigterm) {
  const ScratchDirectory directory("smoke");
  const std::string journal = (directory / "journal.sqlite").string();
  ChildOptions inherited_stderr;
  inherited_stderr.stderr_to = ChildOptions::Stderr::inherit;
  BondlineProcess serve("serve",
                        {"serve", "--listen", "127.0.0.1:0", "--rtf", "0", "--journal", journal, "--quiet"},
                        inherited_stderr);

  const std::optional<std::string> line = serve.waitForLine("", kLineTimeout_s);
  ASSERT_TRUE(line) << "no line on stdout";
  const std::string text = *line + "\n";
  EXPECT_THAT(text, MatchesRegex("bondline serve: listening on 127\\.0\\.0\\.1:[0-9]+\n"));
  const auto port = static_cast<std::uint16_t>(std::stoul(text.substr(text.rfind(':') + 1)));
  api::ClientOptions options;
  options.port = port;
  options.timeout = std::chrono::milliseconds(2000);
  const api::HttpClient client(options);
  int status = 0;
  const SteadyClock wall;
  while (wall.nowSeconds() < 60.0) {
    status = client.request("GET", "/v1/health").status;
    if (status == 200) break;
    EXPECT_EQ(status, 503) << "starting: unavailable, never an error";
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  EXPECT_EQ(status, 200);
  EXPECT_EQ(client.request("GET", "/v1/missions").status, 200);

  serve.sendSignal(SIGTERM);
  ASSERT_TRUE(serve.waitForExit(kExitTimeout_s)) << "SIGTERM did not end serve";
  EXPECT_TRUE(serve.exitCode().has_value()) << "ended by a signal";
  EXPECT_EQ(serve.exitCode(), 0);
  EXPECT_EQ(serve.stdoutText(), text) << "exactly one line on stdout, got another: " << serve.stdoutText();
  EXPECT_TRUE(fs::exists(journal));
}

// The HTTP flags reach the server: allowed hosts, protected reads, stream caps.
TEST(ServeCliTest, GivenTheHttpFlagsThenTheServerKeepsThem) {
  const ScratchDirectory directory("flags");
  BondlineProcess serve("serve",
                        {"serve", "--listen", "127.0.0.1:0", "--rtf", "0", "--journal", directory.path("journal.sqlite"),
                         "--quiet", "--token", "T0k", "--protect-reads", "--allowed-host", "bridge.example",
                         "--max-streams-per-client", "1"});
  const std::optional<std::string> line = serve.waitForLine("", kLineTimeout_s);
  ASSERT_TRUE(line) << "no line on stdout";
  const auto port = static_cast<std::uint16_t>(std::stoul(line->substr(line->rfind(':') + 1)));
  const auto raw = [&](const std::string& request) {
    const int socket = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in address{};
    address.sin_family = AF_INET;
    address.sin_port = htons(port);
    address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    EXPECT_EQ(::connect(socket, reinterpret_cast<sockaddr*>(&address), sizeof address), 0);
    EXPECT_EQ(::send(socket, request.data(), request.size(), MSG_NOSIGNAL), static_cast<ssize_t>(request.size()));
    std::string answer;
    char chunk[4096];
    timeval wait{2, 0};
    ::setsockopt(socket, SOL_SOCKET, SO_RCVTIMEO, &wait, sizeof wait);
    for (ssize_t got; (got = ::recv(socket, chunk, sizeof chunk, 0)) > 0;) answer.append(chunk, static_cast<std::size_t>(got));
    ::close(socket);
    return answer.substr(0, 12);
  };
  const std::string get = "GET /v1/missions HTTP/1.1\r\nConnection: close\r\n";
  EXPECT_EQ(raw(get + "Host: bridge.example\r\nAuthorization: Bearer T0k\r\n\r\n"), "HTTP/1.1 200");
  EXPECT_EQ(raw(get + "Host: 127.0.0.1\r\nAuthorization: bearer T0k\r\n\r\n"), "HTTP/1.1 200");
  EXPECT_EQ(raw(get + "Host: evil.example\r\nAuthorization: Bearer T0k\r\n\r\n"), "HTTP/1.1 421");
  EXPECT_EQ(raw(get + "Host: 127.0.0.1\r\n\r\n"), "HTTP/1.1 401");
  // The metrics are a read like the others; the dashboard's page loads without the token.
  const std::string metrics = "GET /metrics HTTP/1.1\r\nConnection: close\r\nHost: 127.0.0.1\r\n";
  EXPECT_EQ(raw(metrics + "\r\n"), "HTTP/1.1 401");
  EXPECT_EQ(raw(metrics + "Authorization: Bearer T0k\r\n\r\n"), "HTTP/1.1 200");
  EXPECT_EQ(raw("GET / HTTP/1.1\r\nConnection: close\r\nHost: 127.0.0.1\r\n\r\n"), "HTTP/1.1 200");
  // One stream per client: a held one, then the next is 429.
  const int held = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(port);
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(::connect(held, reinterpret_cast<sockaddr*>(&address), sizeof address), 0);
  const std::string stream = "GET /v1/events HTTP/1.1\r\nHost: 127.0.0.1\r\nAuthorization: Bearer T0k\r\n\r\n";
  ASSERT_EQ(::send(held, stream.data(), stream.size(), MSG_NOSIGNAL), static_cast<ssize_t>(stream.size()));
  char first[12];
  ASSERT_EQ(::recv(held, first, sizeof first, MSG_WAITALL), 12);
  EXPECT_EQ(std::string(first, 12), "HTTP/1.1 200");
  EXPECT_EQ(raw("GET /v1/events HTTP/1.1\r\nHost: 127.0.0.1\r\nAuthorization: Bearer T0k\r\nConnection: close\r\n\r\n"),
            "HTTP/1.1 429");
  ::close(held);
  serve.sendSignal(SIGTERM);
  ASSERT_TRUE(serve.waitForExit(kExitTimeout_s));
  EXPECT_EQ(serve.exitCode(), 0);
}

TEST(ServeCliTest, GivenBadInputThenExit2NamesTheFlagAndNothingIsCreated) {
  const ScratchDirectory directory("bad");
  const std::string journal = " --journal " + (directory / "journal.sqlite").string();
  struct Case {
    std::string arguments;
    std::string message;
  };
  for (const Case& bad : std::vector<Case>{
           {"--rtf -1", "--rtf '-1': must be >= 0"},
           {"--rtf fast", "--rtf 'fast': not a finite number"},
           {"--external-agents", "--domain: required with --external-agents"},
           {"--external-agents --domain 7 --rtf 2", "--rtf: only for the embedded world"},
           {"--domain 999", "--domain '999': must be a DDS domain id within [0, 232]"},
           {"--listen 127.0.0.1:99999", "--listen '127.0.0.1:99999'"},
           {"--scenario no_such_scenario", "no_such_scenario: no such file, and not an embedded scenario"},
           {"--dds-config /nonexistent.xml --domain 7", "--dds-config"},
           {"--max-connections 0", "--max-connections '0': must be a whole number >= 1"},
           {"--max-streams-per-client many", "--max-streams-per-client 'many': must be a whole number >= 1"},
           {"--read-timeout -1", "--read-timeout '-1': must be within (0, 1000000] s"},
           {"--heartbeat soon", "--heartbeat 'soon': not a finite number"},
           {"--protect-reads", "--protect-reads: needs a token"},
           {"--allowed-host a/b", "--allowed-host 'a/b': must be a host name or address without port or brackets"},
       }) {
    const CommandResult result = runBondline("serve " + bad.arguments + journal);
    EXPECT_EQ(result.exit_code, 2) << bad.arguments << "\n" << result.output;
    EXPECT_THAT(result.output, HasSubstr(bad.message)) << bad.arguments;
    EXPECT_FALSE(fs::exists(directory / "journal.sqlite")) << bad.arguments;
  }
  // A port someone else holds.
  const int holder = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(bind(holder, reinterpret_cast<sockaddr*>(&address), sizeof address), 0);
  ASSERT_EQ(listen(holder, 1), 0);
  socklen_t length = sizeof address;
  getsockname(holder, reinterpret_cast<sockaddr*>(&address), &length);
  const std::string port = std::to_string(ntohs(address.sin_port));
  const CommandResult taken = runBondline("serve --listen 127.0.0.1:" + port + journal);
  close(holder);
  EXPECT_EQ(taken.exit_code, 2) << taken.output;
  EXPECT_THAT(taken.output, HasSubstr("--listen 127.0.0.1:" + port + ": cannot bind"));
  EXPECT_FALSE(fs::exists(directory / "journal.sqlite"));
}

}  // namespace
}  // namespace bondline::testing
