#pragma once
// Heavy computing off the control tick. What takes milliseconds (the
// approach's plan: TOPP-RA and two model-in-the-loop rehearsals, about 0.1 s;
// the camera's blob perception, 2-4 ms a frame) is handed to a ComputeWorker
// as a job, and the agent keeps flying its last setpoint until the worker says
// the result may be used. The control tick never waits for it.
//
// When a result may be used is the worker's business:
// - ThreadComputeWorker runs the jobs in order on a thread of its own. On a
//   vehicle a result is ready as soon as the job is done. In simulation the
//   result is ready `modelled_latency_s` of agent time after the job started,
//   and the simulation calls awaitDue(t) before it ticks the agent at t: if the
//   computer was slower than the model, the simulated world waits for it, so a
//   run replays exactly whatever the machine's load.
// - InlineComputeWorker runs each job at once in the caller (unit tests,
//   tools), ready after the same modelled latency.
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>

namespace bondline {

// A started job: keeps its state alive for the worker and the skill that
// waits for it (either may go first: a pre-empted skill drops its ticket).
class ComputeTicket {
 public:
  ComputeTicket() = default;
  bool valid() const { return state_ != nullptr; }
  double dueSeconds() const;  // agent time from which the result may be used

 private:
  friend class InlineComputeWorker;
  friend class ThreadComputeWorker;
  struct State;
  explicit ComputeTicket(std::shared_ptr<State> state) : state_(std::move(state)) {}
  std::shared_ptr<State> state_;
};

class ComputeWorker {
 public:
  virtual ~ComputeWorker() = default;
  // Starts `job` at agent time `time_s`. The job must own everything it reads
  // and writes (it may outlive the skill that started it).
  [[nodiscard]] virtual ComputeTicket start(double time_s, std::function<void()> job) = 0;
  // True once the job has run and its result may be used at agent time `time_s`.
  [[nodiscard]] virtual bool ready(const ComputeTicket& ticket, double time_s) const = 0;
};

class InlineComputeWorker final : public ComputeWorker {
 public:
  explicit InlineComputeWorker(double modelled_latency_s = 0.0);
  [[nodiscard]] ComputeTicket start(double time_s, std::function<void()> job) override;
  [[nodiscard]] bool ready(const ComputeTicket& ticket, double time_s) const override;

 private:
  double latency_s_;
};

class ThreadComputeWorker final : public ComputeWorker {
 public:
  // `modelled_latency_s`: none on a vehicle (ready when done); in simulation
  // the modelled computing time (see the header comment).
  explicit ThreadComputeWorker(std::optional<double> modelled_latency_s);
  ~ThreadComputeWorker() override;  // finishes the job that is running, drops the queued ones
  ThreadComputeWorker(const ThreadComputeWorker&) = delete;
  ThreadComputeWorker& operator=(const ThreadComputeWorker&) = delete;

  [[nodiscard]] ComputeTicket start(double time_s, std::function<void()> job) override;
  [[nodiscard]] bool ready(const ComputeTicket& ticket, double time_s) const override;
  // Simulation only: returns once every job due at or before `time_s` is done.
  // The usual case, nothing due yet, is one atomic load here, no call.
  void awaitDue(double time_s) {
    if (time_s >= earliest_due_s_.load()) awaitDueLocked(time_s);
  }

 private:
  void run();
  void awaitDueLocked(double time_s);
  void refreshEarliestDue();  // under the lock

  std::optional<double> latency_s_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::condition_variable finished_;
  std::deque<std::shared_ptr<ComputeTicket::State>> queue_;
  std::deque<std::shared_ptr<ComputeTicket::State>> pending_;  // started, not yet done, in start order
  // The earliest due time among the pending jobs (+inf: none), read without
  // the lock: awaitDue runs before every agent tick and almost never waits.
  std::atomic<double> earliest_due_s_;
  bool stopping_ = false;
  std::thread thread_;
};

}  // namespace bondline
