#include "bondline/runner/run_loop.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <thread>

#include "bondline/runner/simulated_fleet.hpp"

namespace bondline::runner {
namespace {

constexpr double kLongestSleep_s = 0.05;  // a stop request waits at most this long

}  // namespace

Pacer::Pacer(double real_time_factor, const Clock& wall, double max_lag_s)
    : real_time_factor_(real_time_factor), wall_(wall), max_lag_s_(max_lag_s) {}

void Pacer::pace(double simulated_s, const std::function<bool()>& stop) {
  if (!(real_time_factor_ > 0.0)) return;
  if (!simulated_start_s_) {
    simulated_start_s_ = simulated_s;
    wall_start_s_ = wall_.nowSeconds();
  }
  const auto ahead = [&] {
    return wall_start_s_ + (simulated_s - *simulated_start_s_) / real_time_factor_ - wall_.nowSeconds();
  };
  for (double wait = ahead(); wait > 0.0; wait = ahead()) {
    if (stop && stop()) return;
    std::this_thread::sleep_for(std::chrono::duration<double>(std::min(wait, kLongestSleep_s)));
  }
  if (ahead() < -max_lag_s_) {
    // Too slow for the asked pace: go on from here rather than race to catch up.
    simulated_start_s_ = simulated_s;
    wall_start_s_ = wall_.nowSeconds();
  }
}

// Whether idling slows the run down: its own pace is faster (or unbounded).
bool idlePaceApplies(const RunLoopOptions& options) {
  return options.idle_real_time_factor > 0.0 &&
         (!(options.real_time_factor > 0.0) || options.real_time_factor > options.idle_real_time_factor);
}

RunLoopEnd runFleet(SimulatedFleet& fleet, const RunLoopOptions& options, const RunLoopHooks& hooks) {
  const SteadyClock wall;
  Pacer pacer(options.real_time_factor, wall);
  Pacer idle_pacer(options.idle_real_time_factor, wall);
  const bool may_idle = hooks.idle && idlePaceApplies(options);
  bool idling = false;
  ProgressLine progress(options.show_progress && hooks.progress);
  double next_progress_wall_s = 0.0;
  for (;;) {
    if (options.until_s && fleet.timeSeconds() >= *options.until_s - 1e-12) return RunLoopEnd::time_limit;
    if (hooks.stop_requested && hooks.stop_requested()) return RunLoopEnd::stopped;
    const bool exchanged = fleet.step();
    if (hooks.after_step) hooks.after_step();
    if (!exchanged) continue;
    const double now = fleet.timeSeconds();
    if (hooks.after_exchange) hooks.after_exchange(now);
    if (hooks.done && hooks.done(now)) return RunLoopEnd::done;
    if (const bool idle = may_idle && hooks.idle(); idle != idling) {
      // Each pace counts from the switch: idle time is neither made up nor raced through.
      idling = idle;
      (idling ? idle_pacer : pacer).restart();
    }
    (idling ? idle_pacer : pacer).pace(now, hooks.stop_requested);
    if (progress.enabled() && wall.nowSeconds() >= next_progress_wall_s) {
      next_progress_wall_s = wall.nowSeconds() + options.progress_period_s;
      progress.show(hooks.progress(now));
    }
  }
}

ProgressLine::ProgressLine(bool enabled) : enabled_(enabled && isatty(STDERR_FILENO)) {}

ProgressLine::~ProgressLine() {
  if (shown_) std::fprintf(stderr, "\n");
}

void ProgressLine::show(const std::string& text) {
  if (!enabled_) return;
  std::fprintf(stderr, "\r\033[K%s", text.c_str());
  std::fflush(stderr);
  shown_ = true;
}

void ProgressLine::print(const std::string& line) {
  std::fprintf(stderr, "%s%s\n", enabled_ && shown_ ? "\r\033[K" : "", line.c_str());
  shown_ = false;
}

}  // namespace bondline::runner
