#include "p3dx/daemon/avoidance_step.hpp"

#include <algorithm>
#include <cstdio>
#include <utility>

#include "p3dx/daemon/run_messages.hpp"

namespace p3dx::daemon {

namespace {

// "(x, y)" of a point, cm resolution, for the reason of a blocked run.
std::string where(double x, double y) {
  char text[64];
  std::snprintf(text, sizeof text, "(%.2f, %.2f)", x, y);
  return text;
}

// The layer's cells block this far round their centres (half the cell's diagonal).
double cellRadius(const avoidance::LocalLayerParams& layer) {
  return 0.75 * layer.resolution;
}

}  // namespace

AvoidanceStep::AvoidanceStep(const avoidance::AvoidanceParams& params,
                             const map::OccupancyGrid& grid, AvoidancePlanning planning,
                             const trajectory::Trajectory& reference)
    : params_(params),
      planning_(std::move(planning)),
      map_(grid, planning_.cspace),
      guard_(params, &map_),
      replanner_(grid, planning_.cspace, planning_.planner, params.replan_memory),
      detour_planner_(grid, {planning_.cspace.robot_radius, 0.0}, planning_.planner),
      reference_(&reference),
      waypoints_(planning_.waypoints.empty() ? std::vector<Eigen::Vector2d>{planning_.goal}
                                             : planning_.waypoints),
      waypoint_samples_(avoidance::waypointSamples(reference, waypoints_)) {
  plans_.reserve(static_cast<std::size_t>(2 * params.max_replans + 64));
  cells_.reserve(4096);
  if (planning_.threaded) worker_ = std::thread([this] { workerLoop(); });
}

AvoidanceStep::~AvoidanceStep() {
  if (!worker_.joinable()) return;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  worker_.join();
}

AvoidanceStep::Job AvoidanceStep::makeJob(const geometry::Pose2& pose,
                                          const control::TrackOutput& track, double now_s,
                                          bool detour) {
  Job job;
  job.detour = detour;
  job.utime = toUtime(now_s);
  job.request.start = pose;
  job.request.keep_obstacles = !detour;
  job.request.stamp_s = now_s;
  job.request.obstacle_radius = cellRadius(params_.layer);
  guard_.layer().occupiedCells(now_s, cells_);
  job.request.obstacles = cells_;
  // The waypoints still ahead of the nearest sample (the goal always).
  for (std::size_t i = 0; i < waypoints_.size(); ++i) {
    const bool last = i + 1 == waypoints_.size();
    if (last ||
        (waypoint_samples_[i] < reference_->size() && waypoint_samples_[i] > track.ref_index)) {
      job.request.waypoints.push_back(waypoints_[i]);
    }
  }
  job.max_length = reference_->back().s - track.ref.s + params_.detour_max_extra;
  return job;
}

AvoidanceStep::Result AvoidanceStep::work(const Job& job) {
  Result r;
  r.detour = job.detour;
  r.result = (job.detour ? detour_planner_ : replanner_).plan(job.request);
  if (!r.result.ok) return r;
  const trajectory::Trajectory& ref = r.result.reference;
  const double length = ref.back().s - ref.front().s;
  if (job.detour && length > job.max_length) {
    r.result.ok = false;
    r.result.error = "no local detour (the way round is " + std::to_string(length) + " m)";
    return r;
  }
  auto plan = std::make_unique<AvoidancePlan>();
  plan->reference = std::move(r.result.reference);
  plan->waypoints = r.result.waypoints;
  plan->waypoint_samples = avoidance::waypointSamples(plan->reference, plan->waypoints);
  plan->detour = job.detour;
  try {
    plan->tracker = std::make_unique<control::Tracker>(
        plan->reference, planning_.goal, planning_.tracker, planning_.sonar, planning_.period_s);
  } catch (const std::exception& e) {
    r.result.ok = false;
    r.result.error = std::string("the new reference cannot be tracked: ") + e.what();
    return r;
  }
  plan->message = makePlan(plan->reference, plan->waypoints, job.utime);
  r.plan = std::move(plan);
  return r;
}

void AvoidanceStep::workerLoop() {
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    wake_.wait(lock, [this] { return stop_ || job_ != nullptr; });
    if (stop_) return;
    const std::unique_ptr<Job> job = std::move(job_);
    lock.unlock();
    auto result = std::make_unique<Result>(work(*job));
    lock.lock();
    result_ = std::move(result);
  }
}

void AvoidanceStep::submit(Job job) {
  planning_now_ = true;
  if (!planning_.threaded) {
    result_ = std::make_unique<Result>(work(job));
    return;
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    job_ = std::make_unique<Job>(std::move(job));
  }
  wake_.notify_one();
}

bool AvoidanceStep::poll(Result& out) {
  std::unique_lock<std::mutex> lock(mutex_, std::defer_lock);
  if (planning_.threaded && !lock.try_lock()) return false;  // never wait on the worker
  if (result_ == nullptr) return false;
  out = std::move(*result_);
  result_.reset();
  planning_now_ = false;
  return true;
}

void AvoidanceStep::adopt(std::unique_ptr<AvoidancePlan> plan) {
  plans_.push_back(std::move(plan));
  const AvoidancePlan& p = *plans_.back();
  reference_ = &p.reference;
  waypoints_ = p.waypoints;
  waypoint_samples_ = p.waypoint_samples;
  (p.detour ? detours_ : replans_) += 1;
  guard_.resetWait();
  held_since_ = -1.0;
  detour_tried_ = false;
  out_.mode = AvoidanceMode::kNewPlan;
}

const AvoidanceOutput& AvoidanceStep::step(const geometry::Pose2& pose,
                                           const robot::RobotState& state, double now_s,
                                           const control::TrackOutput& track) {
  out_.guard = guard_.step(pose, state, now_s, track.command);
  out_.command = out_.guard.command;
  out_.mode = AvoidanceMode::kGuard;
  const avoidance::GuardMode g = out_.guard.mode;
  if (g == avoidance::GuardMode::kBumpFault) {
    out_.mode = AvoidanceMode::kBumpFault;
    return out_;
  }
  const bool held = g == avoidance::GuardMode::kWaiting || g == avoidance::GuardMode::kReplanDue;
  if (!held && !planning_now_) {
    held_since_ = -1.0;
    detour_tried_ = false;
    return out_;
  }
  if (held && held_since_ < 0.0) held_since_ = now_s;
  if (!planning_now_) {
    if (g == avoidance::GuardMode::kReplanDue) {
      if (static_cast<int>(replans_) >= params_.max_replans) {
        blocked_ = "blocked at " + where(pose.x, pose.y) + ": still shut after " +
                   std::to_string(replans_) + " replans";
        out_.mode = AvoidanceMode::kBlocked;
        out_.command = {};
        return out_;
      }
      submit(makeJob(pose, track, now_s, false));
    } else if (!detour_tried_ && now_s - held_since_ >= params_.detour_after) {
      detour_tried_ = true;
      submit(makeJob(pose, track, now_s, true));
    }
  }
  if (planning_now_) {
    out_.mode = AvoidanceMode::kPlanning;
    out_.command = {};  // held stopped while planning
    Result r;
    if (poll(r)) {
      max_plan_s_ = std::max(max_plan_s_, r.result.plan_time_s);
      if (r.plan != nullptr) {
        adopt(std::move(r.plan));
      } else if (!r.detour) {
        blocked_ = "blocked at " + where(pose.x, pose.y) + ": " + r.result.error;
        out_.mode = AvoidanceMode::kBlocked;
      }  // a refused detour: wait on, the replan comes at wait_timeout
    }
  }
  return out_;
}

}  // namespace p3dx::daemon
