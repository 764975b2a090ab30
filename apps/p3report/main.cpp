/// p3report: the figures of a run, from an LCM log (lcm-logger or p3dxd --record).
///
///   p3report LOG --out DIR [--map MAP.yaml]
///
/// Writes DIR/map.png (reference, true, odometry and estimated paths over the map),
/// DIR/omega.png, DIR/v.png, DIR/sonar.png (ranges with the danger distances, beside omega) and
/// DIR/cross_track.png. Exit status: 0; 1 for an unreadable file or a log without P3DX_STATE; 2
/// for a usage error, or when the log is truncated or corrupt (the figures of what could be read
/// are still written).

#include <filesystem>
#include <iostream>
#include <string>

#include <CLI/CLI.hpp>

#include "common/cli.hpp"

#include "p3dx/report/run_figures.hpp"
#include "p3dx/report/run_record.hpp"

int main(int argc, char** argv) {
  CLI::App app{"p3report: PNG figures of a p3dx run from an LCM log"};
  std::string log_path;
  std::string out_dir;
  std::string map_path;
  app.add_option("LOG", log_path, "LCM log (lcm-logger, p3dxd --record)")->required();
  app.add_option("--out", out_dir, "directory for the PNG figures (created)")->required();
  app.add_option("--map", map_path, "map YAML (ROS map_server format) drawn under the paths");
  std::string robot;
  app.add_option("--robot", robot, "only this robot's channels (robot.name) of a shared log");
  p3dx::apps::addVersion(app, "p3report");
  if (const int rc = p3dx::apps::parseCommandLine(app, "p3report", argc, argv); rc >= 0) return rc;

  try {
    p3dx::report::MapImage map;
    if (!map_path.empty()) map = p3dx::report::loadMapImage(map_path);
    p3dx::report::RunRecord run;
    std::string damage;
    const int rc = p3dx::report::readRunLog(log_path, run, damage, robot) ? 0 : 2;
    if (rc != 0) std::cerr << "p3report: " << log_path << ": " << damage << '\n';
    for (const std::string& bad : run.malformed) {
      std::cerr << "p3report: " << log_path << ": " << bad << "; skipped\n";
    }
    if (run.states.empty()) {
      std::cerr << "p3report: " << log_path << ": no P3DX_STATE messages"
                << (rc != 0 ? " before the damage" : "") << "; nothing to plot\n";
      return rc != 0 ? rc : 1;
    }
    std::filesystem::create_directories(out_dir);
    p3dx::report::FigureLog figures;
    const bool ok =
        p3dx::report::writeRunFigures(run, map_path.empty() ? nullptr : &map, out_dir, figures);
    for (const std::string& path : figures.written) std::cout << "wrote " << path << '\n';
    for (const std::string& path : figures.failed) {
      std::cerr << "p3report: cannot write " << std::filesystem::path(path) << '\n';
    }
    std::cout << run.states.size() << " states, " << run.sonars.size() << " sonar, "
              << run.statuses.size() << " status, " << (run.has_plan ? 1 : 0) << " plan";
    // Other p3dx types (particles, simulation truth), other robots' and foreign messages.
    if (run.foreign > 0) std::cout << ", " << run.foreign << " not drawn";
    if (run.undecodable > 0) std::cout << ", " << run.undecodable << " malformed (skipped)";
    std::cout << '\n';
    if (rc != 0) {
      std::cerr << "p3report: the log is damaged; the figures show what was read before it\n";
      return rc;
    }
    return ok ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "p3report: " << e.what() << '\n';
    return 1;
  }
}
