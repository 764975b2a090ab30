#include "p3dx/view/view_fleet.hpp"

#include <algorithm>
#include <stdexcept>

#include "p3dx/telemetry/robot_channels.hpp"

namespace p3dx::view {

ViewFleet::ViewFleet(const std::vector<std::string>& robots, ViewModelOptions options)
    : robots_(robots) {
  if (robots_.empty()) throw std::invalid_argument("view: no robot to show");
  for (std::size_t i = 0; i < robots_.size(); ++i) {
    if (std::find(robots_.begin(), robots_.begin() + static_cast<std::ptrdiff_t>(i), robots_[i]) !=
        robots_.begin() + static_cast<std::ptrdiff_t>(i)) {
      throw std::invalid_argument("view: robot '" + robots_[i] + "' given twice");
    }
    models_.push_back(std::make_unique<ViewModel>(robots_[i], options));  // checks the name
  }
}

bool ViewFleet::has(const std::string& robot) const {
  return std::find(robots_.begin(), robots_.end(), robot) != robots_.end();
}

std::string ViewFleet::channelRegex() const {
  if (models_.size() == 1) return models_.front()->channelRegex();
  std::string names;
  for (const std::string& r : robots_) {
    std::string prefix = telemetry::robotChannel(r, "");  // "NAME_"
    prefix.pop_back();
    names += (names.empty() ? "" : "|") + prefix;
  }
  // Every model's regex is NAME_(KINDS): the kinds are the same for all.
  const std::string one = models_.front()->channelRegex();
  return "(" + names + ")_" + one.substr(one.find('('));
}

bool ViewFleet::ingest(const std::string& channel, const void* data, std::size_t size) {
  // A robot's prefix never ends inside another's kind (NAME_ then a kind without "_"), so at
  // most one model takes a channel.
  for (const auto& m : models_) {
    if (m->ingest(channel, data, size)) return true;
  }
  return false;
}

std::vector<std::string> ViewFleet::due(std::int64_t now_us) {
  std::vector<std::string> out;
  for (const auto& m : models_) {
    std::vector<std::string> f = m->due(now_us);
    out.insert(out.end(), std::make_move_iterator(f.begin()), std::make_move_iterator(f.end()));
  }
  return out;
}

std::vector<std::string> ViewFleet::snapshot(const ViewHello& hello) const {
  std::vector<std::string> out{helloFrame(hello)};
  for (const auto& m : models_) {
    std::vector<std::string> f = m->snapshot();
    out.insert(out.end(), std::make_move_iterator(f.begin()), std::make_move_iterator(f.end()));
  }
  return out;
}

void ViewFleet::reset() {
  for (const auto& m : models_) m->reset();
}

std::int64_t ViewFleet::badMessages() const {
  std::int64_t n = 0;
  for (const auto& m : models_) n += m->badMessages();
  return n;
}

}  // namespace p3dx::view
