#include "p3dx/robot/sonar_sequence.hpp"

#include "p3dx/robot/p3dx_params.hpp"

namespace p3dx::robot {

SonarSequence defaultSonarSequence() {
  SonarSequence s;
  for (int i = 0; i < kNumFrontSonars; ++i) s.push_back(i);
  return s;
}

std::string sonarSequenceError(const SonarSequence& sequence) {
  if (sequence.empty()) return "is empty (at least one sonar)";
  if (sequence.size() > kMaxSonarSequence) {
    return "has " + std::to_string(sequence.size()) + " firings (at most " +
           std::to_string(kMaxSonarSequence) + ")";
  }
  for (const int n : sequence) {
    if (n < 0 || n >= kNumFrontSonars) {
      return "names sonar " + std::to_string(n) + " (the front sonars are 0..7)";
    }
  }
  return "";
}

std::string formatSonarSequence(const SonarSequence& sequence) {
  std::string out = "[";
  for (std::size_t i = 0; i < sequence.size(); ++i) {
    out += (i == 0 ? "" : ", ") + std::to_string(sequence[i]);
  }
  return out + "]";
}

}  // namespace p3dx::robot
