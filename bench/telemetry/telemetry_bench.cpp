// What the control loop pays for telemetry: TelemetryWorker::offer() of a state snapshot, and
// the worker's encode of a state_t.

#include <benchmark/benchmark.h>

#include "p3dx/telemetry/telemetry_worker.hpp"
#include "support/blocking_publisher.hpp"

namespace p3dx::telemetry {
namespace {

/// Accepts everything, keeps nothing.
class NullPublisher final : public Publisher {
 public:
  bool publish(const std::string&, const void*, std::size_t) override { return true; }
};

void BM_OfferState(benchmark::State& bench) {
  NullPublisher null;
  TelemetryWorkerOptions options;
  options.capacity = 1024;
  TelemetryWorker worker(null, options);
  p3dx::state_t state{};
  for (auto _ : bench) {
    state.utime += 1;
    benchmark::DoNotOptimize(worker.offer(state));
  }
  worker.stop();
  bench.counters["dropped"] = static_cast<double>(worker.dropped());
}
BENCHMARK(BM_OfferState);

void BM_OfferStateQueueFull(benchmark::State& bench) {
  // The worst case for the loop short of contention: the queue is full and offer() drops.
  test_support::BlockingPublisher blocked;
  TelemetryWorkerOptions options;
  options.capacity = 4;
  TelemetryWorker worker(blocked, options);
  p3dx::state_t state{};
  for (auto _ : bench) benchmark::DoNotOptimize(worker.offer(state));
  blocked.release();
  worker.stop();
}
BENCHMARK(BM_OfferStateQueueFull);

void BM_EncodeState(benchmark::State& bench) {
  p3dx::state_t state{};
  std::vector<std::uint8_t> buffer;
  for (auto _ : bench) {
    state.utime += 1;
    benchmark::DoNotOptimize(encode(state, buffer));
  }
}
BENCHMARK(BM_EncodeState);

}  // namespace
}  // namespace p3dx::telemetry

BENCHMARK_MAIN();
