// Costs of the motion planner (issue 4): the TOPP-RA time parametrisation of a
// seeded random path through 8 waypoints, for 6 DoFs (UAV pose without roll and
// pitch, plus the arm) and 13 DoFs (the paper's full waypoint, eq. 18, every DoF
// limited: the worst case), at N = 100 and 1000 gridpoints; and, separately,
// sampling the result at 100 Hz.
#include <benchmark/benchmark.h>

#include <malloc.h>

#include <Eigen/Core>

#include "bondline/agents/planning/cubic_spline_path.hpp"
#include "bondline/agents/planning/toppra.hpp"
#include "bondline/agents/planning/trajectory_sampler.hpp"
#include "bondline/core/random.hpp"

namespace {

using namespace bondline::planning;

constexpr int kWaypoints = 8;

struct Problem {
  CubicSplinePath path;
  ToppraLimits limits;
};

// Waypoints within +-2 (m, rad), limits 0.3-1 like the reference's (0.35-0.6).
Problem randomProblem(int dofs) {
  bondline::RandomStream random(2026, "planning-bench-" + std::to_string(dofs));
  Eigen::MatrixXd waypoints(kWaypoints, dofs);
  for (int i = 0; i < kWaypoints; ++i) {
    for (int j = 0; j < dofs; ++j) waypoints(i, j) = random.uniform(-2.0, 2.0);
  }
  Problem problem{CubicSplinePath::fromWaypoints(waypoints).value(), {}};
  problem.limits.velocity.resize(dofs);
  problem.limits.acceleration.resize(dofs);
  for (int j = 0; j < dofs; ++j) {
    problem.limits.velocity[j] = random.uniform(0.3, 1.0);
    problem.limits.acceleration[j] = random.uniform(0.3, 1.0);
  }
  return problem;
}

// args: DoFs, gridpoints. A whole solve from a built path: rows, both passes,
// the peaks inside the stages.
void BM_Parametrise(benchmark::State& state) {
  const Problem problem = randomProblem(static_cast<int>(state.range(0)));
  const ToppraOptions options{static_cast<int>(state.range(1))};
  for (auto _ : state) {
    const auto result = solveToppra(problem.path, problem.limits, options);
    benchmark::DoNotOptimize(result.value().x.data());
    if (!result.ok()) state.SkipWithError(result.message().c_str());
  }
  const auto result = solveToppra(problem.path, problem.limits, options);
  state.counters["duration_s"] = gridpointTimes(result.value()).back();
  state.counters["slowdown"] = result.value().slowdown;
}
BENCHMARK(BM_Parametrise)
    ->Args({6, 100})
    ->Args({13, 100})
    ->Args({6, 1000})
    ->Args({13, 1000})
    ->Unit(benchmark::kMicrosecond);

// args: DoFs, gridpoints. Sampling at Ts = 0.01 s only, the parametrisation
// given. The result is 0.7-1.1 MB (three samples x DoFs matrices): warm, the
// allocator hands back the pages the last iteration freed (main() pins its
// thresholds so that holds in any order); cold, every page is a fresh one
// from the kernel (BM_SampleColdPages).
void sampleCase(benchmark::State& state, bool cold_pages) {
  const Problem problem = randomProblem(static_cast<int>(state.range(0)));
  const auto solution = solveToppra(problem.path, problem.limits, {static_cast<int>(state.range(1))});
  std::size_t samples = 0;
  for (auto _ : state) {
    if (cold_pages) {
      state.PauseTiming();
      ::malloc_trim(0);  // the freed result's pages go back to the kernel
      state.ResumeTiming();
    }
    const auto trajectory = sampleTrajectory(problem.path, solution.value());
    benchmark::DoNotOptimize(trajectory.value().position.data());
    samples = trajectory.value().time.size();
  }
  state.counters["samples"] = static_cast<double>(samples);
  state.counters["samples_per_s"] =
      benchmark::Counter(static_cast<double>(samples * state.iterations()), benchmark::Counter::kIsRate);
}
void BM_Sample(benchmark::State& state) {
  sampleCase(state, false);
  state.SetLabel("warm heap");
}
void BM_SampleColdPages(benchmark::State& state) {
  sampleCase(state, true);
  state.SetLabel("cold: fresh pages each call");
}
BENCHMARK(BM_Sample)->Args({6, 100})->Args({13, 100})->Args({13, 1000})->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SampleColdPages)->Args({6, 100})->Args({13, 100})->Args({13, 1000})->Unit(benchmark::kMicrosecond);

}  // namespace

// glibc's malloc moves its mmap and trim thresholds up as large blocks are
// freed, so whether a result's 0.2-0.4 MB matrices come from pages already
// mapped or from fresh, kernel-zeroed ones depended on the cases run before
// it: BM_Sample/6/100
// measured 223 us in suite order and 950-1266 us alone (issue 18; one run of
// it alone took 116 926 minor page faults, 359 with the thresholds pinned).
// Pinned here, every case sees the same heap in any order;
// BM_SampleColdPages measures the cold cost.
int main(int argc, char** argv) {
  ::mallopt(M_MMAP_THRESHOLD, 64 << 20);
  ::mallopt(M_TRIM_THRESHOLD, 256 << 20);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
