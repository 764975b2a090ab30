// Trials of the particle filter outside the test suite.
//   mcl_trials lap [seeds=5] [particles=500] [key=value ...] [trace=FILE.csv]
//       the fifth-floor lap, `field` odometry error, driven on the estimate; per-seed figures.
//   mcl_trials maps [MAP.yaml ...]
//       a look at the sonar model on real building maps (default: /work/shared/maps/*.yaml).
// Keys: sigma_hit, max_dist, z_hit, z_rand, beam_exponent, alpha1..4, max_usable_range,
// cone_rays, cone_half_deg, update_min_d, non_free_weight, resample_threshold, cruise, kld.

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "p3dx/localization/odometry_only.hpp"
#include "p3dx/localization/particle_filter.hpp"
#include "p3dx/map/occupancy_grid.hpp"
#include "p3dx/mission/waypoints.hpp"
#include "p3dx/sim/sonar_model.hpp"
#include "p3dx/sim/world.hpp"
#include "sim_lap.hpp"

using namespace p3dx;
using localization::McLParams;

namespace {

std::map<std::string, std::string> parseKeys(int argc, char** argv, int first) {
  std::map<std::string, std::string> kv;
  for (int i = first; i < argc; ++i) {
    const std::string a = argv[i];
    const auto eq = a.find('=');
    if (eq == std::string::npos) {
      kv["_" + std::to_string(i)] = a;
    } else {
      kv[a.substr(0, eq)] = a.substr(eq + 1);
    }
  }
  return kv;
}

double get(const std::map<std::string, std::string>& kv, const std::string& k, double def) {
  const auto it = kv.find(k);
  return it == kv.end() ? def : std::atof(it->second.c_str());
}

McLParams paramsFrom(const std::map<std::string, std::string>& kv) {
  McLParams p;
  p.num_particles = static_cast<int>(get(kv, "particles", p.num_particles));
  p.field.sigma_hit = get(kv, "sigma_hit", p.field.sigma_hit);
  p.field.max_dist = get(kv, "max_dist", p.field.max_dist);
  p.z_hit = get(kv, "z_hit", p.z_hit);
  p.z_rand = get(kv, "z_rand", p.z_rand);
  p.beam_exponent = get(kv, "beam_exponent", p.beam_exponent);
  p.motion.alpha1 = get(kv, "alpha1", p.motion.alpha1);
  p.motion.alpha2 = get(kv, "alpha2", p.motion.alpha2);
  p.motion.alpha3 = get(kv, "alpha3", p.motion.alpha3);
  p.motion.alpha4 = get(kv, "alpha4", p.motion.alpha4);
  p.max_usable_range = get(kv, "max_usable_range", p.max_usable_range);
  p.cone_rays = static_cast<int>(get(kv, "cone_rays", p.cone_rays));
  p.cone_half_angle =
      get(kv, "cone_half_deg", p.cone_half_angle * 180.0 / geometry::kPi) * geometry::kPi / 180.0;
  p.update_min_d = get(kv, "update_min_d", p.update_min_d);
  p.non_free_weight = get(kv, "non_free_weight", p.non_free_weight);
  p.resample_threshold = get(kv, "resample_threshold", p.resample_threshold);
  p.kld = get(kv, "kld", 0.0) != 0.0;
  p.specular_weight = get(kv, "specular_weight", p.specular_weight);
  p.max_incidence =
      get(kv, "max_incidence_deg", p.max_incidence * 180.0 / geometry::kPi) * geometry::kPi / 180.0;
  p.through_wall_weight = get(kv, "through_wall_weight", p.through_wall_weight);
  p.through_margin = get(kv, "through_margin", p.through_margin);
  p.field.corner_ratio = get(kv, "corner_ratio", p.field.corner_ratio);
  p.path_check = get(kv, "path_check", p.path_check ? 1.0 : 0.0) != 0.0;
  p.path_window = get(kv, "path_window", p.path_window);
  p.path_radius = get(kv, "path_radius", p.path_radius);
  p.path_readings = static_cast<int>(get(kv, "path_readings", p.path_readings));
  p.path_margin = get(kv, "path_margin", p.path_margin);
  return p;
}

int lap(const std::map<std::string, std::string>& kv) {
  const std::string root = P3DX_SOURCE_DIR;
  const map::OccupancyGrid grid = map::loadMap(root + "/maps/fifth_floor.yaml");
  const auto wp = mission::readWaypoints(root + "/maps/fifth_floor_mission.txt");
  const geometry::Pose2 start = mission::startPose(wp);
  const int seeds = static_cast<int>(get(kv, "seeds", 5));
  const McLParams p = paramsFrom(kv);
  localization::testing::LapOptions opt;
  opt.cruise = get(kv, "cruise", opt.cruise);
  const bool odometry = get(kv, "odometry", 0.0) != 0.0;
  std::ofstream trace;
  if (kv.count("trace")) {
    trace.open(kv.at("trace"));
    trace << "seed,t,true_x,true_y,true_theta,est_x,est_y,est_theta,odo_x,odo_y,odo_theta\n";
  }
  int ok = 0;
  double worst_rms = 0.0, worst_max = 0.0;
  for (int s = 1; s <= seeds; ++s) {
    sim::SimParams sp;
    sp.seed = static_cast<std::uint64_t>(s);
    sim::OdometryErrorKind kind = sim::OdometryErrorKind::kField;
    if (kv.count("odometry_error")) sim::parseOdometryErrorKind(kv.at("odometry_error"), kind);
    sp.odometry = sim::odometryErrorPreset(kind);
    sp.initial_pose = start;
    if (get(kv, "people", 0.0) != 0.0) {
      // People walking up and down three corridors (the robot does not avoid them here:
      // collisions count, the estimate error is the point).
      auto person = [](double ax, double ay, double bx, double by, double delay) {
        sim::Person walker;
        walker.a = {ax, ay};
        walker.b = {bx, by};
        walker.speed = 1.0;
        walker.start_delay = delay;
        return walker;
      };
      sp.people = {person(14.0, 5.0, 30.0, 5.0, 0.0), person(34.0, 9.0, 34.0, 18.0, 20.0),
                   person(30.0, 20.0, 8.0, 20.0, 40.0)};
    }
    if (trace.is_open()) {
      opt.trace = [&](double t, const geometry::Pose2& a, const geometry::Pose2& b,
                      const geometry::Pose2& c) {
        trace << s << ',' << t << ',' << a.x << ',' << a.y << ',' << a.theta << ',' << b.x << ','
              << b.y << ',' << b.theta << ',' << c.x << ',' << c.y << ',' << c.theta << '\n';
      };
    }
    localization::testing::LapResult r;
    if (odometry) {
      localization::OdometryOnly odo(start);
      r = localization::testing::runLap(grid, wp, sp, odo, opt);
    } else {
      localization::ParticleFilter pf(grid, p, start, 1000 + static_cast<std::uint64_t>(s));
      r = localization::testing::runLap(grid, wp, sp, pf, opt);
      const localization::Health h = pf.health();
      std::printf("seed %d: path checks %llu, path relocalizations %llu, last margin %.1f\n", s,
                  static_cast<unsigned long long>(h.path_checks),
                  static_cast<unsigned long long>(h.path_relocalizations), h.path_margin);
    }
    const bool good = r.reached && r.final_error_m < 0.15 && r.collisions == 0;
    ok += good ? 1 : 0;
    worst_rms = std::max(worst_rms, r.estimate_rms_m);
    worst_max = std::max(worst_max, r.estimate_max_m);
    std::printf(
        "seed %2d %s final %.3f rms %.3f max %.3f drift %.3f coll %d travel %.1f m "
        "time %.0f s\n",
        s, good ? "ok  " : "FAIL", r.final_error_m, r.estimate_rms_m, r.estimate_max_m,
        r.odometry_drift_m, r.collisions, r.travelled_m, r.duration_s);
  }
  std::printf("%d/%d in the lab within 0.15 m; worst rms %.3f, worst max %.3f\n", ok, seeds,
              worst_rms, worst_max);
  return 0;
}

// A look at the sonar model on a real map: random free poses, simulated sonar readings (the
// simulator's cone model on the same map), then the filter's log-likelihood of the true pose
// against poses offset by 0.2 m laterally / along / 5 degrees.
int maps(const std::map<std::string, std::string>& kv) {
  std::vector<std::string> files;
  for (const auto& [k, v] : kv) {
    if (k[0] == '_') files.push_back(v);
  }
  if (files.empty()) {
    for (const char* f : {"intel_lab", "mit_stata_basement", "utexas_gdc3", "willow_garage"}) {
      files.push_back(std::string("/work/shared/maps/") + f + ".yaml");
    }
  }
  const McLParams p = paramsFrom(kv);
  for (const auto& file : files) {
    map::OccupancyGrid grid;
    try {
      grid = map::loadMap(file);
    } catch (const std::exception& e) {
      std::printf("%s: %s\n", file.c_str(), e.what());
      continue;
    }
    const sim::World world(grid, {}, {}, {}, true);
    localization::ParticleFilter pf(grid, p, geometry::Pose2{}, 1);
    const localization::LikelihoodField& field = pf.field();
    std::mt19937_64 rng(5);
    std::uniform_int_distribution<int> uc(0, grid.width() - 1), ur(0, grid.height() - 1);
    std::uniform_real_distribution<double> ut(-geometry::kPi, geometry::kPi);
    sim::SonarParams sonar;
    int poses = 0, beams = 0, echoes = 0, usable = 0;
    double sum_d = 0.0;
    std::vector<double> endpoint_d;
    int better[4] = {0, 0, 0, 0};
    int ties[4] = {0, 0, 0, 0};
    const geometry::Pose2 offsets[4] = {{0.2, 0.0, 0.0},
                                        {0.0, 0.2, 0.0},
                                        {0.0, 0.0, 5.0 * geometry::kPi / 180.0},
                                        {-0.2, 0.0, 0.0}};
    for (int tries = 0; tries < 200000 && poses < 400; ++tries) {
      const int c = uc(rng), r = ur(rng);
      if (grid.at(c, r) != map::CellState::kFree) continue;
      const Eigen::Vector2d xy = grid.cellCenter(c, r);
      if (!field.isFreeAt(xy.x(), xy.y()) || field.distanceAt(xy) < 0.35) continue;
      const geometry::Pose2 pose{xy.x(), xy.y(), ut(rng)};
      std::vector<localization::ParticleFilter::Beam> bs;
      for (int i = 0; i < robot::kNumFrontSonars; ++i) {
        const double z = sim::sonarRangeNoisy(world, pose, robot::kFrontSonarMounts[i], sonar, rng);
        ++beams;
        if (z < sonar.max_range) ++echoes;
        if (z >= p.min_range && z < p.max_usable_range) {
          ++usable;
          const geometry::Pose2 sp = geometry::compose(pose, robot::kFrontSonarMounts[i]);
          const double d =
              field.distanceAt({sp.x + z * std::cos(sp.theta), sp.y + z * std::sin(sp.theta)});
          sum_d += d;
          endpoint_d.push_back(d);
          bs.push_back({robot::kFrontSonarMounts[i], z});
        }
      }
      if (bs.empty()) continue;
      ++poses;
      const double ll = pf.logLikelihood(pose, bs);
      for (int k = 0; k < 4; ++k) {
        const double lo = pf.logLikelihood(geometry::compose(pose, offsets[k]), bs);
        if (ll > lo + 1e-9) ++better[k];
        if (std::abs(ll - lo) <= 1e-9) ++ties[k];
      }
    }
    std::sort(endpoint_d.begin(), endpoint_d.end());
    auto pct = [&](double q) {
      return endpoint_d.empty() ? 0.0
                                : endpoint_d[static_cast<std::size_t>(q * (endpoint_d.size() - 1))];
    };
    std::printf(
        "%s: %dx%d @ %.3f m; %d poses: echoes %.0f%%, usable (< %.1f m) %.0f%%; axis end point "
        "to wall: median %.3f p90 %.3f mean %.3f m\n  true pose beats (ties) an offset of "
        "0.2 m along %.0f%% (%.0f%%), 0.2 m lateral %.0f%% (%.0f%%), 5 deg %.0f%% (%.0f%%), "
        "-0.2 m along %.0f%% (%.0f%%)\n",
        file.c_str(), grid.width(), grid.height(), grid.resolution(), poses,
        100.0 * echoes / std::max(beams, 1), p.max_usable_range,
        100.0 * usable / std::max(beams, 1), pct(0.5), pct(0.9),
        sum_d / std::max<std::size_t>(endpoint_d.size(), 1), 100.0 * better[0] / std::max(poses, 1),
        100.0 * ties[0] / std::max(poses, 1), 100.0 * better[1] / std::max(poses, 1),
        100.0 * ties[1] / std::max(poses, 1), 100.0 * better[2] / std::max(poses, 1),
        100.0 * ties[2] / std::max(poses, 1), 100.0 * better[3] / std::max(poses, 1),
        100.0 * ties[3] / std::max(poses, 1));
  }
  return 0;
}

// Log-likelihood of simulated readings at a true pose against along-track / lateral offsets.
int profile(const std::map<std::string, std::string>& kv) {
  const map::OccupancyGrid grid =
      map::loadMap(std::string(P3DX_SOURCE_DIR) + "/maps/fifth_floor.yaml");
  const sim::World world(grid, {}, {}, {}, true);
  const McLParams p = paramsFrom(kv);
  localization::ParticleFilter pf(grid, p, geometry::Pose2{}, 1);
  const geometry::Pose2 pose{get(kv, "x", 20.0), get(kv, "y", 5.5),
                             get(kv, "theta_deg", 0.0) * geometry::kPi / 180.0};
  sim::SonarParams sonar;
  std::mt19937_64 rng(3);
  {
    int near = 0, with = 0;
    const auto& f = pf.field();
    for (int i = 0; i < f.width() * f.height(); ++i) {
      if (f.hitLikelihood(i) < 0.5) continue;
      ++near;
      double nx = 0.0, ny = 0.0;
      f.nearestNormal(i, nx, ny);
      if (nx != 0.0 || ny != 0.0) ++with;
    }
    std::printf("cells near walls: %d, with a normal: %d\n", near, with);
  }
  std::vector<localization::ParticleFilter::Beam> bs;
  for (int i = 0; i < robot::kNumFrontSonars; ++i) {
    const double z = sim::sonarRangeNoisy(world, pose, robot::kFrontSonarMounts[i], sonar, rng);
    std::printf("sonar %d: %.3f\n", i, z);
    if (z >= p.min_range && z < p.max_usable_range) bs.push_back({robot::kFrontSonarMounts[i], z});
  }
  if (get(kv, "perbeam", 0.0) > 0.0) {
    // Per sonar: mean of ll(+0.1 along) - ll(-0.1 along) over the sweep, and readings.
    const double len = get(kv, "perbeam", 0.0);
    for (int i = 0; i < robot::kNumFrontSonars; ++i) {
      double sum = 0.0, sum_z = 0.0;
      int n = 0, used = 0;
      for (double s = 0.0; s < len; s += 0.07) {
        const geometry::Pose2 q = geometry::compose(pose, {s, 0.0, 0.0});
        const double z = sim::sonarRangeNoisy(world, q, robot::kFrontSonarMounts[i], sonar, rng);
        ++n;
        if (!(z >= p.min_range && z < p.max_usable_range)) continue;
        ++used;
        sum_z += z;
        std::vector<localization::ParticleFilter::Beam> one{{robot::kFrontSonarMounts[i], z}};
        sum += pf.logLikelihood(geometry::compose(q, {0.1, 0.0, 0.0}), one) -
               pf.logLikelihood(geometry::compose(q, {-0.1, 0.0, 0.0}), one);
      }
      std::printf("sonar %d: used %d/%d mean z %.2f  mean ll(+0.1)-ll(-0.1) %+.4f\n", i, used, n,
                  used ? sum_z / used : 0.0, used ? sum / used : 0.0);
    }
    return 0;
  }
  if (get(kv, "sweep", 0.0) > 0.0) {
    // Average over poses from x0 to x1 along the heading: where is the likelihood's peak?
    std::vector<double> sum_along(13, 0.0), sum_lat(13, 0.0);
    int n = 0;
    const double len = get(kv, "sweep", 0.0);
    for (double s = 0.0; s < len; s += 0.07) {
      const geometry::Pose2 q = geometry::compose(pose, {s, 0.0, 0.0});
      bs.clear();
      for (int i = 0; i < robot::kNumFrontSonars; ++i) {
        const double z = sim::sonarRangeNoisy(world, q, robot::kFrontSonarMounts[i], sonar, rng);
        if (z >= p.min_range && z < p.max_usable_range)
          bs.push_back({robot::kFrontSonarMounts[i], z});
      }
      const double l0 = pf.logLikelihood(q, bs);
      for (int k = 0; k < 13; ++k) {
        const double d = -0.3 + 0.05 * k;
        sum_along[k] += pf.logLikelihood(geometry::compose(q, {d, 0.0, 0.0}), bs) - l0;
        sum_lat[k] += pf.logLikelihood(geometry::compose(q, {0.0, d, 0.0}), bs) - l0;
      }
      ++n;
    }
    for (int k = 0; k < 13; ++k) {
      std::printf("mean offset %+.2f: along %+.3f lateral %+.3f\n", -0.3 + 0.05 * k,
                  sum_along[k] / n, sum_lat[k] / n);
    }
    return 0;
  }
  for (double d = -0.3; d <= 0.301; d += 0.05) {
    std::printf("offset %+.2f: along %.3f lateral %.3f\n", d,
                pf.logLikelihood(geometry::compose(pose, {d, 0.0, 0.0}), bs),
                pf.logLikelihood(geometry::compose(pose, {0.0, d, 0.0}), bs));
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string mode = argc > 1 ? argv[1] : "lap";
  const auto kv = parseKeys(argc, argv, 2);
  if (mode == "lap") return lap(kv);
  if (mode == "maps") return maps(kv);
  if (mode == "profile") return profile(kv);
  std::fprintf(stderr, "usage: mcl_trials lap|maps [key=value ...]\n");
  return 2;
}
