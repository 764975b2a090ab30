// p3dx-emu: an emulated Pioneer P3-DX controller (ARCOS) on a pseudo-terminal or TCP port.
//
//   p3dx-emu                                   # pty, empty world; prints the pty path
//   p3dx-emu --tcp 8101                        # like MobileSim
//   p3dx-emu --map maps/fifth_floor.yaml --pose 2.0,3.5,1.57
//   p3dx-emu --config config/lab.yaml          # the daemon's map, sim world and start pose
//   p3dx-emu --corrupt 0.1 --stall-at 5 --stall-for 1   # fault injection
//
// The first line on stdout is the endpoint (the pty path, or 127.0.0.1:PORT); status lines go
// to stderr. Runs until SIGINT / SIGTERM or --duration.
#include <signal.h>

#include <cmath>
#include <cstdio>
#include <ctime>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>

#include <CLI/CLI.hpp>

#include "common/cli.hpp"

#include "p3dx/arcos/emulator.hpp"
#include "p3dx/arcos/sim_world.hpp"
#include "p3dx/daemon/config.hpp"
#include "p3dx/map/occupancy_grid.hpp"
#include "p3dx/mission/waypoints.hpp"

namespace {

using p3dx::arcos::Emulator;
using p3dx::arcos::EmulatorStatus;

// "x,y,theta": three finite numbers and nothing else ("1,2,3junk" is refused).
bool parsePose(const std::string& text, p3dx::geometry::Pose2& pose) {
  std::istringstream in(text);
  char c1 = 0, c2 = 0;
  in >> pose.x >> c1 >> pose.y >> c2 >> pose.theta;
  if (!in || c1 != ',' || c2 != ',') return false;
  in >> std::ws;
  return in.eof() && std::isfinite(pose.x) && std::isfinite(pose.y) && std::isfinite(pose.theta);
}

const char* stateName(p3dx::arcos::EmuState s) {
  switch (s) {
    case p3dx::arcos::EmuState::kWait:
      return "wait";
    case p3dx::arcos::EmuState::kSync1:
      return "sync1";
    case p3dx::arcos::EmuState::kSync2:
      return "sync2";
    case p3dx::arcos::EmuState::kSynced:
      return "synced";
    case p3dx::arcos::EmuState::kOpen:
      return "open";
  }
  return "?";
}

void printStatus(const EmulatorStatus& s, double t) {
  std::fprintf(stderr,
               "t=%.1f state=%s pose=(%.3f, %.3f, %.3f) v=%.3f w=%.3f motors=%d stop=%d "
               "sips=%zu rx=%zu bad=%zu watchdog=%d closes=%d\n",
               t, stateName(s.state), s.true_pose.x, s.true_pose.y, s.true_pose.theta, s.v, s.omega,
               s.motors_enabled, s.stop_button, s.sips_sent, s.packets_rx, s.checksum_failures,
               s.watchdog_trips, s.closes);
}

double monoNow() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"p3dx-emu: an emulated Pioneer P3-DX (ARCOS) on a pty or TCP port"};
  int tcp_port = -1;
  std::string config_path, map_path, pose_text, name = "p3dx-emu", subclass = "p3dx-sh";
  std::uint64_t seed = 1;
  p3dx::arcos::FaultConfig faults;
  p3dx::arcos::EmulatorParams params;
  double stall_at = -1, stall_for = 1.0, drop_at = -1, drop_for = 1.0, stop_at = -1;
  double duration = 0.0, status_period = 1.0;
  app.add_option("--tcp", tcp_port, "listen on 127.0.0.1:PORT instead of a pty (0 = any)")
      ->check(CLI::Range(0, 65535));
  app.add_option("--config", config_path,
                 "daemon YAML: its map, sim world (obstacles, people, odometry error, limits) "
                 "and true start pose (initial_pose or the first waypoint, + sim offset)");
  app.add_option("--map", map_path, "map YAML: the world of the simulator physics");
  app.add_option("--pose", pose_text, "true start pose x,y,theta (m, m, rad); default 0,0,0");
  app.add_option("--name", name, "robot name in the SYNC2 reply");
  app.add_option("--subclass", subclass, "SYNC2 subclass (p3dx-sh; p3dx uses 0.485 mm/unit)");
  app.add_option("--seed", seed, "seed of the physics noise and of the faults");
  app.add_option("--accel", params.trans_accel, "translational acceleration, m/s^2")
      ->check(CLI::PositiveNumber);
  app.add_option("--rot-accel", params.rot_accel, "rotational acceleration, rad/s^2")
      ->check(CLI::PositiveNumber);
  app.add_option("--watchdog", params.watchdog_s, "watchdog time, s")->check(CLI::PositiveNumber);
  app.add_option("--corrupt", faults.corrupt_fraction, "fraction of sent packets with a bit flip")
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--drop", faults.drop_fraction, "fraction of sent packets dropped")
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--garbage", faults.garbage_fraction, "fraction of packets after junk bytes")
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--input-corrupt", faults.input_corrupt_fraction,
                 "fraction of received packets discarded as corrupted")
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--stall-at", stall_at, "stop sending SIPs at this time (s)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--stall-for", stall_for, "SIP stall duration (s)")->check(CLI::NonNegativeNumber);
  app.add_option("--drop-link-at", drop_at, "cut the link at this time (s)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--drop-link-for", drop_for, "link cut duration (s)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--stop-button-at", stop_at, "latch the STOP button at this time (s)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--duration", duration, "exit after this many seconds (0 = until a signal)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--status-period", status_period, "status line period on stderr (0 = none)")
      ->check(CLI::NonNegativeNumber);
  p3dx::apps::addVersion(app, "p3dx-emu");
  if (const int rc = p3dx::apps::parseCommandLine(app, "p3dx-emu", argc, argv); rc >= 0) return rc;

  p3dx::geometry::Pose2 pose;
  p3dx::sim::SimParams sim_params;
  sim_params.seed = seed;
  if (!config_path.empty()) {
    try {
      const p3dx::daemon::DaemonConfig config = p3dx::daemon::loadConfig(config_path);
      if (map_path.empty()) map_path = config.map;
      sim_params = config.sim.params;
      if (config.initial_pose) {
        pose = *config.initial_pose;
      } else if (!config.waypoints.empty()) {
        pose = p3dx::mission::startPose(p3dx::mission::readWaypoints(config.waypoints));
      }
      const p3dx::geometry::Pose2& o = config.sim.initial_pose_offset;
      pose = {pose.x + o.x, pose.y + o.y, p3dx::geometry::wrapAngle(pose.theta + o.theta)};
      const auto& l = sim_params.limits;
      params.trans_accel = l.accel;
      params.trans_decel = l.decel;
      params.rot_accel = l.rot_accel;
      params.rot_decel = l.rot_decel;
      params.max_v = l.max_v;
      params.max_omega = l.max_omega;
    } catch (const std::exception& e) {
      std::cerr << "p3dx-emu: " << e.what() << "\n";
      return 2;
    }
  } else {
    params.trans_decel = params.trans_accel;
    params.rot_decel = params.rot_accel;
  }
  if (!pose_text.empty() && !parsePose(pose_text, pose)) {
    std::cerr << "p3dx-emu: --pose must be x,y,theta, got '" << pose_text << "'\n";
    return 2;
  }
  params.identity.name = name;
  params.identity.subclass = subclass;
  faults.seed = static_cast<std::uint32_t>(seed);

  // Block the signals before any thread starts; main waits for them below.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);

  std::unique_ptr<p3dx::arcos::EmuWorld> world;
  try {
    if (!map_path.empty()) {
      sim_params.initial_pose = pose;
      world = std::make_unique<p3dx::arcos::SimCoreWorld>(p3dx::map::loadMap(map_path), sim_params);
    } else {
      world = std::make_unique<p3dx::arcos::UnicycleWorld>(pose);
    }
  } catch (const std::exception& e) {
    std::cerr << "p3dx-emu: " << e.what() << "\n";
    return 1;
  }

  Emulator emu(params, std::move(world));
  try {
    if (tcp_port >= 0) {
      const int port = emu.listenTcp(tcp_port);
      std::cout << "127.0.0.1:" << port << std::endl;
    } else {
      std::cout << emu.openPty() << std::endl;
    }
  } catch (const std::exception& e) {
    std::cerr << e.what() << "\n";
    return 1;
  }
  emu.setFaults(faults);
  emu.start();

  const double t0 = monoNow();
  double next_status = status_period > 0 ? status_period : 1e300;
  bool stalled = false, dropped = false, stopped = false;
  for (;;) {
    timespec wait{0, 50 * 1000 * 1000};
    if (sigtimedwait(&signals, nullptr, &wait) > 0) break;
    const double t = monoNow() - t0;
    if (duration > 0 && t >= duration) break;
    if (!stalled && stall_at >= 0 && t >= stall_at) {
      emu.stallSips(stall_for);
      stalled = true;
    }
    if (!dropped && drop_at >= 0 && t >= drop_at) {
      emu.dropLink(drop_for);
      dropped = true;
    }
    if (!stopped && stop_at >= 0 && t >= stop_at) {
      emu.setStopButton(true);
      stopped = true;
    }
    if (t >= next_status) {
      printStatus(emu.status(), t);
      next_status += status_period;
    }
  }
  printStatus(emu.status(), monoNow() - t0);
  emu.stop();
  return 0;
}
