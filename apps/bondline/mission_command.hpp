#pragma once
// `bondline mission submit|get|list|pause|resume|abort|watch`: the HTTP client
// of the mission API. Exit codes: 0 done (watch: the mission completed), 1 the
// server refused (404, 409) or the watched mission did not complete, 2 bad
// input (a flag, or the server's 400/401/413/415 with every field it named),
// 3 the server could not be reached.
#include <memory>

namespace CLI {
class App;
}

namespace bondline::apps {

class MissionCommands {
 public:
  // Adds the `mission` group and its subcommands to `app`.
  explicit MissionCommands(CLI::App& app);
  ~MissionCommands();
  MissionCommands(const MissionCommands&) = delete;
  MissionCommands& operator=(const MissionCommands&) = delete;

  bool selected() const;  // after parsing: a mission subcommand was given
  int run() const;

  struct State;

 private:
  std::unique_ptr<State> state_;
};

}  // namespace bondline::apps
