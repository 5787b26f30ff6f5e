#pragma once
// `bondline sweep [--trials N] [--seed S] [--jobs J] [--cure-s T] [ranges]`:
// the envelope study (runner/envelope_study.hpp). Every range flag takes
// LOW,HIGH. Exit status: 0 the study ran and every mission's verdict agreed
// with the truth record; 1 a trial's verdict contradicted the truth, or a
// trial crashed or timed out; 2 bad flags (the flag named, nothing run).
#include <memory>

namespace CLI {
class App;
}

namespace bondline::apps {

class SweepCommand {
 public:
  explicit SweepCommand(CLI::App& app);  // adds the `sweep` subcommand
  ~SweepCommand();
  SweepCommand(const SweepCommand&) = delete;
  SweepCommand& operator=(const SweepCommand&) = delete;

  bool selected() const;
  int run() const;

  struct State;

 private:
  std::unique_ptr<State> state_;
};

}  // namespace bondline::apps
