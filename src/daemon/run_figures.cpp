// RunFigures (declared in run_summary.hpp): apart from the summary's formatting because it
// needs the tracker's output type (the control module).
#include <algorithm>
#include <cmath>

#include "p3dx/control/tracker.hpp"
#include "p3dx/daemon/run_summary.hpp"
#include "p3dx/localization/health.hpp"

namespace p3dx::daemon {

void RunFigures::addOdometry(const geometry::Pose2& odom) {
  last_step_m_ = have_odom_ ? geometry::distance(last_odom_, odom) : 0.0;
  distance_m_ += last_step_m_;
  last_odom_ = odom;
  have_odom_ = true;
}

void RunFigures::addCycle(const control::TrackOutput& out, const geometry::Pose2& pose,
                          const geometry::Pose2* truth) {
  if (out.danger_level >= 1) ++sonar_level1_cycles_;
  if (out.danger_level >= 2) ++sonar_level2_cycles_;
  if (!converged_ && std::fabs(out.e_y) < convergence_e_y_) converged_ = true;
  double cross_track = out.e_y;
  if (truth != nullptr) {
    const double err = geometry::distance(*truth, pose);
    est_sq_ += err * err;
    est_max_ = std::max(est_max_, err);
    ++est_n_;
    // Lateral offset of the true pose from the reference sample's line.
    cross_track = -std::sin(out.ref.theta) * (truth->x - out.ref.x) +
                  std::cos(out.ref.theta) * (truth->y - out.ref.y);
  }
  if (converged_ && out.phase == control::TrackPhase::kTracking) {
    ct_sq_ += cross_track * cross_track;
    ct_max_ = std::max(ct_max_, std::fabs(cross_track));
    ++ct_n_;
  }
}

void RunFigures::addHealth(const localization::Health& h, double dt) {
  have_health_ = true;
  confidence_ = static_cast<int>(h.confidence);
  if (h.confidence == localization::Confidence::kUncertain) uncertain_s_ += dt;
  if (h.confidence == localization::Confidence::kLost) lost_s_ += dt;
  if (h.confidence != localization::Confidence::kLocalized) not_localized_m_ += last_step_m_;
  min_ratio_ = std::min(min_ratio_, h.ratio);
  recovery_particles_ = h.injected;
  resets_ = h.resets;
  if (h.path_checks > path_checks_) max_path_margin_ = std::max(max_path_margin_, h.path_margin);
  path_checks_ = h.path_checks;
  path_relocalizations_ = h.path_relocalizations;
  path_check_waits_ = h.path_check_waits;
  path_check_max_wait_s_ = h.path_check_max_wait_s;
}

void RunFigures::fill(RunSummary& s, bool with_truth) const {
  if (have_health_) {
    s.confidence = localization::confidenceName(static_cast<localization::Confidence>(confidence_));
    s.uncertain_s = uncertain_s_;
    s.lost_s = lost_s_;
    s.not_localized_m = not_localized_m_;
    s.min_likelihood_ratio = min_ratio_;
    s.recovery_particles = recovery_particles_;
    s.localization_resets = resets_;
    s.path_checks = path_checks_;
    s.path_relocalizations = path_relocalizations_;
    s.max_path_margin = path_checks_ > 0 ? max_path_margin_ : 0.0;
    s.path_check_waits = path_check_waits_;
    s.path_check_max_wait_s = path_check_max_wait_s_;
  }
  s.distance_m = distance_m_;
  s.sonar_level1_cycles = sonar_level1_cycles_;
  s.sonar_level2_cycles = sonar_level2_cycles_;
  s.rms_cross_track_m = ct_n_ > 0 ? std::sqrt(ct_sq_ / static_cast<double>(ct_n_)) : 0.0;
  s.max_cross_track_m = ct_max_;
  if (with_truth) {
    s.estimate_rms_m = est_n_ > 0 ? std::sqrt(est_sq_ / static_cast<double>(est_n_)) : 0.0;
    s.estimate_max_m = est_max_;
  }
}

}  // namespace p3dx::daemon
