#include "p3dx/localization/localization_runner.hpp"

#include <stdexcept>
#include <utility>

namespace p3dx::localization {

LocalizationRunner::LocalizationRunner(std::unique_ptr<Localizer> localizer, RunMode mode)
    : localizer_(std::move(localizer)), mode_(mode) {
  if (!localizer_) throw std::invalid_argument("LocalizationRunner: null localizer");
  snapshot_.correction = localizer_->correction();
  snapshot_.estimate = localizer_->estimate();
  snapshot_.spread = localizer_->spread();
  snapshot_.health = localizer_->health();
}

LocalizationRunner::~LocalizationRunner() {
  stop();
}

void LocalizationRunner::start() {
  if (mode_ != RunMode::kThreaded || worker_.joinable()) return;
  {
    std::lock_guard<std::mutex> lock(mailbox_mutex_);
    stop_requested_ = false;
    mailbox_full_ = false;
  }
  worker_ = std::thread([this] { run(); });
}

void LocalizationRunner::stop() {
  if (!worker_.joinable()) return;
  {
    std::lock_guard<std::mutex> lock(mailbox_mutex_);
    stop_requested_ = true;
  }
  mailbox_cv_.notify_one();
  worker_.join();
}

void LocalizationRunner::push(const LocalizationInput& input) {
  if (mode_ == RunMode::kSynchronous) {
    applyReset();
    localizer_->update(input.odom, input.sonar, input.stamp_s);
    publish(input, 0);
    offerCloud(input.stamp_s);
    return;
  }
  {
    std::lock_guard<std::mutex> lock(mailbox_mutex_);
    if (mailbox_full_) ++dropped_;
    mailbox_ = input;
    mailbox_full_ = true;
  }
  mailbox_cv_.notify_one();
}

bool LocalizationRunner::requestResetTo(const geometry::Pose2& robot_world, double std_x,
                                        double std_y, double std_theta) {
  if (!validReset(robot_world, std_x, std_y, std_theta)) return false;
  {
    std::lock_guard<std::mutex> lock(mailbox_mutex_);
    reset_ = {ResetRequest::Kind::kPose, robot_world, std_x, std_y, std_theta};
  }
  return true;
}

void LocalizationRunner::requestResetGlobal() {
  std::lock_guard<std::mutex> lock(mailbox_mutex_);
  reset_ = {};
  reset_.kind = ResetRequest::Kind::kGlobal;
}

void LocalizationRunner::requestSweep() {
  std::lock_guard<std::mutex> lock(mailbox_mutex_);
  sweep_requested_ = true;
}

void LocalizationRunner::applyReset() {
  ResetRequest r;
  bool sweep = false;
  {
    std::lock_guard<std::mutex> lock(mailbox_mutex_);
    r = reset_;
    reset_ = {};
    sweep = sweep_requested_;
    sweep_requested_ = false;
  }
  if (sweep) localizer_->startSweep();
  if (r.kind == ResetRequest::Kind::kPose) {
    localizer_->resetTo(r.pose, r.std_x, r.std_y, r.std_theta);
  } else if (r.kind == ResetRequest::Kind::kGlobal) {
    localizer_->resetGlobal();
  }
}

void LocalizationRunner::setCloudSink(CloudSink sink, double period_s) {
  std::lock_guard<std::mutex> lock(cloud_mutex_);
  cloud_sink_ = period_s > 0.0 ? std::move(sink) : CloudSink{};
  cloud_period_s_ = period_s;
  last_cloud_stamp_s_ = -1.0;
}

void LocalizationRunner::offerCloud(double stamp_s) {
  std::lock_guard<std::mutex> lock(cloud_mutex_);
  if (!cloud_sink_) return;
  if (last_cloud_stamp_s_ >= 0.0 && stamp_s - last_cloud_stamp_s_ < cloud_period_s_) return;
  cloud_.count = localizer_->sampleParticles(cloud_.samples.data(), ParticleCloud::kCapacity);
  if (cloud_.count == 0) return;
  last_cloud_stamp_s_ = stamp_s;
  cloud_.total = localizer_->spread().particles;
  cloud_.stamp_s = stamp_s;
  cloud_sink_(cloud_);
}

LocalizationSnapshot LocalizationRunner::latest() const {
  std::lock_guard<std::mutex> lock(snapshot_mutex_);
  return snapshot_;
}

geometry::Pose2 LocalizationRunner::worldPose(const geometry::Pose2& odom) const {
  return geometry::compose(latest().correction, odom);
}

void LocalizationRunner::publish(const LocalizationInput& input, std::uint64_t dropped) {
  LocalizationSnapshot s;
  s.correction = localizer_->correction();
  s.estimate = localizer_->estimate();
  s.spread = localizer_->spread();
  s.health = localizer_->health();
  s.stamp_s = input.stamp_s;
  s.filter_updates = localizer_->filterUpdates();
  std::lock_guard<std::mutex> lock(snapshot_mutex_);
  s.inputs = snapshot_.inputs + 1;
  s.dropped = dropped;
  snapshot_ = s;
}

void LocalizationRunner::run() {
  LocalizationInput input;
  for (;;) {
    std::uint64_t dropped = 0;
    {
      std::unique_lock<std::mutex> lock(mailbox_mutex_);
      mailbox_cv_.wait(lock, [this] { return mailbox_full_ || stop_requested_; });
      if (stop_requested_) return;
      input = mailbox_;
      mailbox_full_ = false;
      dropped = dropped_;
    }
    applyReset();
    localizer_->update(input.odom, input.sonar, input.stamp_s);
    publish(input, dropped);
    offerCloud(input.stamp_s);
  }
}

}  // namespace p3dx::localization
