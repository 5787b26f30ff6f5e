#pragma once
// The one loop that drives a simulated fleet, for `bondline run` (scripted and
// mission scenarios), `bondline serve` (embedded) and `bondline sim`: step the
// world, let the caller observe every step and every exchange, pace against
// the wall clock at the real-time factor, show progress, stop when asked.
#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "bondline/core/clock.hpp"

namespace bondline::runner {

class SimulatedFleet;

// Keeps simulated time at most `real_time_factor` times faster than the wall
// clock (0: as fast as it goes). A run that falls more than `max_lag_s` of wall
// time behind the pace continues from where it is rather than race to catch up.
class Pacer {
 public:
  Pacer(double real_time_factor, const Clock& wall, double max_lag_s = 1.0);
  // Sleeps until simulated time `simulated_s` is due; the sleep is cut in
  // short slices so that `stop` (when given) is acted on promptly.
  void pace(double simulated_s, const std::function<bool()>& stop = {});
  double realTimeFactor() const { return real_time_factor_; }
  // Forgets the pace so far: the next pace() counts from there (after the run
  // was paced differently for a while).
  void restart() { simulated_start_s_.reset(); }

 private:
  double real_time_factor_;
  const Clock& wall_;
  double max_lag_s_;
  std::optional<double> simulated_start_s_;
  double wall_start_s_ = 0.0;
};

struct RunLoopHooks {
  std::function<void()> after_step;                 // after every world step
  std::function<void(double now_s)> after_exchange; // after every exchange period
  std::function<bool(double now_s)> done;           // checked after each exchange
  std::function<bool()> stop_requested;             // a signal, a session's stop
  std::function<std::string(double now_s)> progress;  // the status line (on a terminal)
  // Nothing to simulate (a service with no mission and its vehicles at rest):
  // while it holds, the run is paced at RunLoopOptions::idle_real_time_factor
  // when that is slower than its own. Checked after each exchange.
  std::function<bool()> idle;
};

enum class RunLoopEnd { done, time_limit, stopped };

struct RunLoopOptions {
  double real_time_factor = 0.0;
  std::optional<double> until_s;         // simulation time at which the run ends
  bool show_progress = false;            // a live status line on stderr when it is a terminal
  double progress_period_s = 0.25;       // wall time between status lines
  // The pace while hooks.idle holds, so that an idle world run as fast as
  // possible does not keep a core busy; <= 0: idle runs at the run's own pace.
  double idle_real_time_factor = 1.0;
};

// Runs until `done`, the time limit or a stop request.
RunLoopEnd runFleet(SimulatedFleet& fleet, const RunLoopOptions& options, const RunLoopHooks& hooks);

// A status line on stderr, rewritten in place; only on a terminal.
class ProgressLine {
 public:
  explicit ProgressLine(bool enabled);
  ~ProgressLine();
  ProgressLine(const ProgressLine&) = delete;
  ProgressLine& operator=(const ProgressLine&) = delete;
  bool enabled() const { return enabled_; }
  void show(const std::string& text);
  // A line of its own that the status line must not overwrite.
  void print(const std::string& line);

 private:
  bool enabled_;
  bool shown_ = false;
};

}  // namespace bondline::runner
