// The `bondline serve` command as a process (a smoke test of the CLI contract;
// the full end-to-end runs are tests of their own): the one stdout line, health
// 200 once the embedded fleet is connected, SIGTERM -> exit 0, bad input ->
// exit 2 with the flag named and nothing created.
#include <gmock/gmock.h>
#include <arpa/inet.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <thread>

#include "bondline/api/http_client.hpp"
#include "bondline/core/clock.hpp"
#include "support/run_bondline.hpp"
#include "support/scratch_directory.hpp"

extern char** environ;

namespace bondline::testing {
namespace {

using ::testing::HasSubstr;
using ::testing::MatchesRegex;
namespace fs = std::filesystem;

TEST(ServeCliTest, GivenAFreePortThenItPrintsOneLineServesHealthAndStopsCleanlyOnSigterm) {
  const ScratchDirectory directory("smoke");
  const std::string journal = (directory / "journal.sqlite").string();
  int out[2];
  ASSERT_EQ(pipe(out), 0);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, out[1], STDOUT_FILENO);
  posix_spawn_file_actions_addclose(&actions, out[0]);
  std::vector<std::string> storage{BONDLINE_BINARY, "serve", "--listen", "127.0.0.1:0", "--rtf", "0",
                                   "--journal", journal, "--quiet"};
  std::vector<char*> argv;
  for (std::string& argument : storage) argv.push_back(argument.data());
  argv.push_back(nullptr);
  pid_t pid = -1;
  ASSERT_EQ(posix_spawn(&pid, BONDLINE_BINARY, &actions, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&actions);
  close(out[1]);

  FILE* stream = fdopen(out[0], "r");
  char line[256] = {0};
  ASSERT_NE(fgets(line, sizeof line, stream), nullptr) << "no line on stdout";
  const std::string text(line);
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

  kill(pid, SIGTERM);
  int wait_status = 0;
  ASSERT_EQ(waitpid(pid, &wait_status, 0), pid);
  EXPECT_TRUE(WIFEXITED(wait_status)) << "ended by a signal";
  EXPECT_EQ(WEXITSTATUS(wait_status), 0);
  EXPECT_EQ(fgets(line, sizeof line, stream), nullptr) << "exactly one line on stdout, got another: " << line;
  fclose(stream);
  EXPECT_TRUE(fs::exists(journal));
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
