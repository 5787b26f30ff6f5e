#pragma once
// Time is always passed in: controllers, estimators and state machines take the
// current time or a dt as an argument. A Clock is what the outermost loop asks.
#include <chrono>
#include <cstdint>

namespace bondline {

class Clock {
 public:
  virtual ~Clock() = default;
  virtual double nowSeconds() const = 0;
};

// Advanced explicitly by whoever steps the simulation. Time is kept as an integer
// count of nanoseconds so that hours of 1 kHz steps accumulate no rounding drift.
class SimulationClock final : public Clock {
 public:
  double nowSeconds() const override { return static_cast<double>(nanoseconds_) * 1e-9; }
  std::int64_t nowNanoseconds() const { return nanoseconds_; }
  void advance(std::int64_t step_nanoseconds) { nanoseconds_ += step_nanoseconds; }
  void reset() { nanoseconds_ = 0; }

 private:
  std::int64_t nanoseconds_ = 0;
};

// Wall time since construction, monotonic.
class SteadyClock final : public Clock {
 public:
  SteadyClock();
  double nowSeconds() const override;

 private:
  std::chrono::steady_clock::time_point start_;
};

std::int64_t secondsToNanoseconds(double seconds);

}  // namespace bondline
