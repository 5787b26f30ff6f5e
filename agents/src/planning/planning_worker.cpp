#include "bondline/agents/planning/planning_worker.hpp"

#include <algorithm>
#include <atomic>

namespace bondline::planning {

struct PlanningTicket::State {
  std::function<void()> job;
  double due_s = 0.0;
  std::atomic<bool> done{false};
};

double PlanningTicket::dueSeconds() const { return state_ ? state_->due_s : 0.0; }

InlinePlanningWorker::InlinePlanningWorker(double modelled_latency_s) : latency_s_(modelled_latency_s) {}

PlanningTicket InlinePlanningWorker::start(double time_s, std::function<void()> job) {
  auto state = std::make_shared<PlanningTicket::State>();
  state->due_s = time_s + latency_s_;
  job();
  state->done.store(true);
  return PlanningTicket(std::move(state));
}

bool InlinePlanningWorker::ready(const PlanningTicket& ticket, double time_s) const {
  return ticket.state_ && ticket.state_->done.load() && time_s >= ticket.state_->due_s;
}

ThreadPlanningWorker::ThreadPlanningWorker(std::optional<double> modelled_latency_s)
    : latency_s_(modelled_latency_s), thread_([this] { run(); }) {}

ThreadPlanningWorker::~ThreadPlanningWorker() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
    queue_.clear();
  }
  wake_.notify_all();
  thread_.join();
}

PlanningTicket ThreadPlanningWorker::start(double time_s, std::function<void()> job) {
  auto state = std::make_shared<PlanningTicket::State>();
  state->job = std::move(job);
  state->due_s = time_s + latency_s_.value_or(0.0);
  {
    std::lock_guard lock(mutex_);
    queue_.push_back(state);
    pending_.push_back(state);
    ++started_;
  }
  wake_.notify_one();
  return PlanningTicket(std::move(state));
}

bool ThreadPlanningWorker::ready(const PlanningTicket& ticket, double time_s) const {
  return ticket.state_ && ticket.state_->done.load() && time_s >= ticket.state_->due_s;
}

void ThreadPlanningWorker::awaitDue(double time_s) {
  std::unique_lock lock(mutex_);
  finished_.wait(lock, [&] {
    return std::none_of(pending_.begin(), pending_.end(), [&](const auto& state) { return state->due_s <= time_s; });
  });
}

std::uint64_t ThreadPlanningWorker::jobsStarted() const {
  std::lock_guard lock(mutex_);
  return started_;
}

void ThreadPlanningWorker::run() {
  for (;;) {
    std::shared_ptr<PlanningTicket::State> state;
    {
      std::unique_lock lock(mutex_);
      wake_.wait(lock, [&] { return stopping_ || !queue_.empty(); });
      if (stopping_) return;
      state = std::move(queue_.front());
      queue_.pop_front();
    }
    state->job();
    state->job = nullptr;  // what the job captured goes now, not with the last ticket
    state->done.store(true);
    {
      std::lock_guard lock(mutex_);
      pending_.erase(std::find(pending_.begin(), pending_.end(), state));
    }
    finished_.notify_all();
  }
}

}  // namespace bondline::planning
