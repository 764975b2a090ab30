#pragma once
/// @file
/// The telemetry thread: the control loop hands it snapshots through a bounded queue and never
/// waits; the worker encodes and publishes them.

#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "p3dx/telemetry/messages.hpp"
#include "p3dx/telemetry/publisher.hpp"

namespace p3dx::telemetry {

/// Channel names used by a TelemetryWorker (defaults: P3DX_STATE, P3DX_SONAR, ...).
struct Channels {
  std::string state = kStateChannel;          ///< for p3dx::state_t
  std::string sonar = kSonarChannel;          ///< for p3dx::sonar_t
  std::string plan = kPlanChannel;            ///< for p3dx::plan_t
  std::string status = kStatusChannel;        ///< for p3dx::status_t
  std::string reply = kReplyChannel;          ///< for p3dx::reply_t
  std::string avoidance = kAvoidanceChannel;  ///< for p3dx::avoidance_t
  std::string sim_truth = kSimTruthChannel;   ///< for p3dx::sim_truth_t (simulation only)
  std::string particles = kParticlesChannel;  ///< for p3dx::particles_t
};

/// Options of a TelemetryWorker.
struct TelemetryWorkerOptions {
  std::size_t capacity = 256;  ///< queue slots (>= 1); a full queue drops new snapshots
  Channels channels;           ///< channel of each message type
  /// Added on the way out to the utime of every state_t, sonar_t (with its range_utime of the
  /// readings taken), plan_t, status_t and avoidance_t, and written into status_t's
  /// loop_clock_offset_us: the daemon stamps its messages with the loop's clock and publishes
  /// them in microseconds since the Unix epoch (the LCM convention; docs/telemetry.md). A
  /// reply_t is stamped with the wall clock already and is left as it is.
  std::int64_t utime_offset_us = 0;
};

/// Counters of a TelemetryWorker (monotonic; read at any time from any thread).
struct TelemetryStats {
  std::uint64_t offered = 0;    ///< offer() calls
  std::uint64_t dropped = 0;    ///< snapshots dropped because the queue was full (or stopped)
  std::uint64_t published = 0;  ///< publishes that succeeded
  std::uint64_t errors = 0;     ///< encodes or publishes that failed (or threw)
};

/// Owns a thread and a fixed-capacity ring of Message slots.
///
/// Real-time contract of offer(): it never blocks on the publisher and never allocates for
/// state_t, sonar_t and status_t snapshots (a plan_t moves its vectors in); it holds a mutex
/// only for an O(1) move into a slot, a mutex the worker also holds only for an O(1) move out.
/// Publishing happens outside that mutex, so a publisher that blocks or fails never stalls the
/// loop: the queue fills, and further snapshots are dropped and counted.
class TelemetryWorker {
 public:
  /// Starts the thread. @p publisher must outlive this worker. Throws std::invalid_argument
  /// when options.capacity is 0.
  explicit TelemetryWorker(Publisher& publisher, TelemetryWorkerOptions options = {});

  /// stop(), then joins.
  ~TelemetryWorker();

  TelemetryWorker(const TelemetryWorker&) = delete;
  TelemetryWorker& operator=(const TelemetryWorker&) = delete;

  /// Queues @p message for publication on the channel of its type. Returns false (and counts a
  /// drop) when the queue is full or the worker is stopped. Non-blocking; real-time safe.
  bool offer(Message message) noexcept;

  /// Blocks until every snapshot queued so far has been published (or failed), or until
  /// @p timeout_s passes. Returns true when the queue drained. Not for the control loop.
  bool flush(double timeout_s);

  /// Publishes what is still queued, then ends the thread and joins it. Idempotent. Blocks as
  /// long as the publisher does. After stop(), offer() drops.
  void stop();

  /// The counters so far.
  TelemetryStats stats() const noexcept;

  /// Snapshots dropped so far (status_t.telemetry_dropped).
  std::uint64_t dropped() const noexcept { return dropped_.load(std::memory_order_relaxed); }

  /// Failed publishes so far (status_t.telemetry_errors).
  std::uint64_t errors() const noexcept { return errors_.load(std::memory_order_relaxed); }

  /// Queue capacity (slots).
  std::size_t capacity() const noexcept { return slots_.size(); }

 private:
  void run();
  const std::string& channelOf(const Message& message) const noexcept;

  Publisher& publisher_;
  Channels channels_;
  std::int64_t utime_offset_us_;

  mutable std::mutex mutex_;
  std::condition_variable wake_;     // worker waits for work / stop
  std::condition_variable drained_;  // flush() waits for an empty queue
  std::vector<Message> slots_;       // the ring, fixed size
  std::size_t head_ = 0;             // next slot to pop
  std::size_t size_ = 0;             // queued slots
  bool busy_ = false;                // worker is publishing a popped snapshot
  bool stopping_ = false;

  std::atomic<std::uint64_t> offered_{0};
  std::atomic<std::uint64_t> dropped_{0};
  std::atomic<std::uint64_t> published_{0};
  std::atomic<std::uint64_t> errors_{0};

  std::thread thread_;  // last: starts after everything above is initialised
};

}  // namespace p3dx::telemetry
