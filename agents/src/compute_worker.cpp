#include "bondline/agents/compute_worker.hpp"

#include <algorithm>
#include <atomic>
#include <limits>

namespace bondline {

struct ComputeTicket::State {
  std::function<void()> job;
  double due_s = 0.0;
  std::atomic<bool> done{false};
};

double ComputeTicket::dueSeconds() const { return state_ ? state_->due_s : 0.0; }

InlineComputeWorker::InlineComputeWorker(double modelled_latency_s) : latency_s_(modelled_latency_s) {}

ComputeTicket InlineComputeWorker::start(double time_s, std::function<void()> job) {
  auto state = std::make_shared<ComputeTicket::State>();
  state->due_s = time_s + latency_s_;
  job();
  state->done.store(true);
  return ComputeTicket(std::move(state));
}

bool InlineComputeWorker::ready(const ComputeTicket& ticket, double time_s) const {
  return ticket.state_ && ticket.state_->done.load() && time_s >= ticket.state_->due_s;
}

void ThreadComputeWorker::refreshEarliestDue() {
  double earliest = std::numeric_limits<double>::infinity();
  for (const auto& state : pending_) earliest = std::min(earliest, state->due_s);
  earliest_due_s_.store(earliest);
}

ThreadComputeWorker::ThreadComputeWorker(std::optional<double> modelled_latency_s)
    : latency_s_(modelled_latency_s),
      earliest_due_s_(std::numeric_limits<double>::infinity()),
      thread_([this] { run(); }) {}

ThreadComputeWorker::~ThreadComputeWorker() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
    queue_.clear();
  }
  wake_.notify_all();
  thread_.join();
}

ComputeTicket ThreadComputeWorker::start(double time_s, std::function<void()> job) {
  auto state = std::make_shared<ComputeTicket::State>();
  state->job = std::move(job);
  state->due_s = time_s + latency_s_.value_or(0.0);
  {
    std::lock_guard lock(mutex_);
    queue_.push_back(state);
    pending_.push_back(state);
    refreshEarliestDue();
  }
  wake_.notify_one();
  return ComputeTicket(std::move(state));
}

bool ThreadComputeWorker::ready(const ComputeTicket& ticket, double time_s) const {
  return ticket.state_ && ticket.state_->done.load() && time_s >= ticket.state_->due_s;
}

void ThreadComputeWorker::awaitDueLocked(double time_s) {
  std::unique_lock lock(mutex_);
  finished_.wait(lock, [&] {
    return std::none_of(pending_.begin(), pending_.end(), [&](const auto& state) { return state->due_s <= time_s; });
  });
}

void ThreadComputeWorker::run() {
  for (;;) {
    std::shared_ptr<ComputeTicket::State> state;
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
      refreshEarliestDue();
    }
    finished_.notify_all();
  }
}

}  // namespace bondline
