#pragma once
// Planning off the control tick. A skill that must plan (the approach: TOPP-RA
// and two model-in-the-loop rehearsals, about 0.1 s of computing) hands the
// work to a PlanningWorker and keeps flying its last setpoint until the
// worker says the result may be used. The control tick never waits for it.
//
// When a result may be used is the worker's business:
// - ThreadPlanningWorker runs the jobs on a thread of its own. On a vehicle a
//   result is ready as soon as the job is done. In simulation the result is
//   ready `modelled_latency_s` of agent time after the job started, and the
//   simulation calls awaitDue(t) before it ticks the agent at t: if the
//   computer was slower than the model, the simulated world waits for it, so
//   a run replays exactly whatever the machine's load.
// - InlinePlanningWorker runs each job at once in the caller (unit tests,
//   tools), ready after the same modelled latency.
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>

namespace bondline::planning {

// A started job: keeps its state alive for the worker and the skill that
// waits for it (either may go first: a pre-empted skill drops its ticket).
class PlanningTicket {
 public:
  PlanningTicket() = default;
  bool valid() const { return state_ != nullptr; }
  double dueSeconds() const;  // agent time from which the result may be used

 private:
  friend class InlinePlanningWorker;
  friend class ThreadPlanningWorker;
  struct State;
  explicit PlanningTicket(std::shared_ptr<State> state) : state_(std::move(state)) {}
  std::shared_ptr<State> state_;
};

class PlanningWorker {
 public:
  virtual ~PlanningWorker() = default;
  // Starts `job` at agent time `time_s`. The job must own everything it reads
  // and writes (it may outlive the skill that started it).
  [[nodiscard]] virtual PlanningTicket start(double time_s, std::function<void()> job) = 0;
  // True once the job has run and its result may be used at agent time `time_s`.
  [[nodiscard]] virtual bool ready(const PlanningTicket& ticket, double time_s) const = 0;
};

class InlinePlanningWorker final : public PlanningWorker {
 public:
  explicit InlinePlanningWorker(double modelled_latency_s = 0.0);
  [[nodiscard]] PlanningTicket start(double time_s, std::function<void()> job) override;
  [[nodiscard]] bool ready(const PlanningTicket& ticket, double time_s) const override;

 private:
  double latency_s_;
};

class ThreadPlanningWorker final : public PlanningWorker {
 public:
  // `modelled_latency_s`: none on a vehicle (ready when done); in simulation
  // the modelled computing time (see the header comment).
  explicit ThreadPlanningWorker(std::optional<double> modelled_latency_s);
  ~ThreadPlanningWorker() override;  // finishes the job that is running, drops the queued ones
  ThreadPlanningWorker(const ThreadPlanningWorker&) = delete;
  ThreadPlanningWorker& operator=(const ThreadPlanningWorker&) = delete;

  [[nodiscard]] PlanningTicket start(double time_s, std::function<void()> job) override;
  [[nodiscard]] bool ready(const PlanningTicket& ticket, double time_s) const override;
  // Simulation only: returns once every job due at or before `time_s` is done.
  void awaitDue(double time_s);
  std::uint64_t jobsStarted() const;

 private:
  void run();

  std::optional<double> latency_s_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::condition_variable finished_;
  std::deque<std::shared_ptr<PlanningTicket::State>> queue_;
  std::deque<std::shared_ptr<PlanningTicket::State>> pending_;  // started, not yet done, in start order
  std::uint64_t started_ = 0;
  bool stopping_ = false;
  std::thread thread_;
};

}  // namespace bondline::planning
