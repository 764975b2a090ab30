#pragma once
/// @file
/// What p3view shows of one robot (docs/view.md): the latest state, sonar, status and plan, the
/// traces of the odometry, the estimate and the truth, and the commands' replies, turned into
/// the JSON frames the page draws. Frames go out rate-limited, whatever the daemon publishes.

#include <cstddef>
#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "p3dx/telemetry/messages.hpp"

namespace p3dx::view {

/// Lets an event through at most once every @p min_interval_us. Pure: time is passed in.
class Throttle {
 public:
  explicit Throttle(std::int64_t min_interval_us) : min_interval_us_(min_interval_us) {}
  /// True (and remembers @p now_us) when at least the interval has passed since the last true.
  bool allow(std::int64_t now_us) {
    if (started_ && now_us - last_us_ < min_interval_us_) return false;
    started_ = true;
    last_us_ = now_us;
    return true;
  }

 private:
  std::int64_t min_interval_us_;
  bool started_ = false;  // a plain flag: GCC 12 misreads an optional here (-Wmaybe-uninitialized)
  std::int64_t last_us_ = 0;
};

/// Static facts about the map the page draws under everything (served as /map.png).
struct MapInfo {
  int width = 0;            ///< px
  int height = 0;           ///< px
  double resolution = 0.0;  ///< m/px
  double origin_x = 0.0;    ///< world position of the image's lower-left corner, m
  double origin_y = 0.0;    ///< m
};

/// How the model limits what goes to the page.
struct ViewModelOptions {
  double max_state_hz = 20.0;           ///< state + sonar frames, at most this often
  double max_status_hz = 20.0;          ///< status and reply frames
  double max_plan_hz = 2.0;             ///< a plan can be hundreds of kB: at most this often
  double max_avoidance_hz = 5.0;        ///< the avoidance step's layer, zone and detour
  double max_sim_hz = 10.0;             ///< the simulator's people and obstacles
  double max_particles_hz = 2.0;        ///< the particle filter's thinned belief
  std::size_t max_trace_points = 4000;  ///< per trace; when full, every other point is dropped
  double trace_spacing = 0.02;          ///< m: a trace point only when moved this far
};

/// Facts the page needs on connecting: who, what it may do, the map.
struct ViewHello {
  std::vector<std::string> robots;  ///< the robot.name of each robot shown
  bool commands = false;            ///< the server signs commands (--key) for this page
  bool replay = false;              ///< the data come from a log
  std::optional<MapInfo> map;       ///< --map given
};

/// The model of one robot's telemetry. Thread-safe: the LCM (or replay) thread ingests and
/// takes due frames; the server's thread takes snapshots for new clients.
class ViewModel {
 public:
  /// @p robot names the channels listened to (NAME_STATE, ...). @throws std::invalid_argument
  /// for a bad robot name or non-positive rates.
  ViewModel(const std::string& robot, ViewModelOptions options = {});

  /// The channels, as an LCM subscription regex: NAME_(STATE|SONAR|PLAN|STATUS|REPLY|...).
  std::string channelRegex() const;

  /// Decodes one message (any channel; other robots' and undecodable ones are counted and
  /// ignored). Returns true when it was one of this robot's.
  bool ingest(const std::string& channel, const void* data, std::size_t size);

  /// The frames due at @p now_us (any monotonic clock, us): each kind that changed since it
  /// was last sent and whose rate allows it now.
  std::vector<std::string> due(std::int64_t now_us);

  /// Everything a newly connected page needs of this robot, in order: plan, status,
  /// avoidance, sim, particles, trace, state (each kind only once received; the trace always).
  /// Every frame of the model names its robot (`"robot"`).
  std::vector<std::string> snapshot() const;

  /// The robot's name.
  const std::string& robot() const noexcept { return robot_; }

  /// Forgets everything received (a replay seeks backwards).
  void reset();

  /// Messages on this robot's channels that did not decode.
  std::int64_t badMessages() const;

 private:
  struct Trace {
    std::vector<float> xy;  // x0, y0, x1, y1, ...
    double spacing = 0.0;
  };
  void addPoint(Trace& trace, double x, double y);
  std::string stateJson() const;
  std::string traceJson() const;

  ViewModelOptions options_;
  std::string robot_;
  std::string prefix_;  // "NAME_"
  mutable std::mutex mutex_;
  std::optional<p3dx::state_t> state_;
  std::optional<p3dx::sonar_t> sonar_;
  std::optional<p3dx::plan_t> plan_;
  std::optional<p3dx::status_t> status_;
  std::optional<p3dx::reply_t> reply_;
  std::optional<p3dx::avoidance_t> avoidance_;
  std::optional<p3dx::sim_truth_t> sim_;
  std::optional<p3dx::particles_t> particles_;
  bool state_new_ = false, plan_new_ = false, status_new_ = false, reply_new_ = false,
       avoidance_new_ = false, sim_new_ = false, particles_new_ = false;
  Throttle state_throttle_, status_throttle_, plan_throttle_, reply_throttle_, avoidance_throttle_,
      sim_throttle_, particles_throttle_;
  Trace odom_, pose_, truth_;
  bool has_first_utime_ = false;  // the first state's utime since reset(): "elapsed"
  std::int64_t first_utime_ = 0;
  std::int64_t bad_messages_ = 0;
};

/// The first frame a page gets: `{"type":"hello","robots":[..],"commands":..,"replay":..,
/// "map":{..}|null}`.
std::string helloFrame(const ViewHello& hello);

}  // namespace p3dx::view
