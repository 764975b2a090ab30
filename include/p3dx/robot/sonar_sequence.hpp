#pragma once
/// @file
/// The front array's firing sequence (ARCOS POLLING, docs/arcos.md "Sonar"): the controller
/// fires one sonar per sonar cycle (40 ms) in this order and starts over, so a sonar that comes
/// twice in a sequence of n is read twice every n x 40 ms. The simulator and the emulator fire
/// in it, the ARCOS driver sends it at connect.

#include <cstddef>
#include <string>
#include <vector>

namespace p3dx::robot {

/// At most this many firings in a sequence (POLLING: at most 16 per array).
inline constexpr std::size_t kMaxSonarSequence = 16;

/// Sonar numbers 0..7 (kFrontSonarMounts' order) in firing order; a number may repeat. The
/// protocol numbers the discs 1..8: the driver adds 1 on the wire.
using SonarSequence = std::vector<int>;

/// The controller's own order, every disc once from the left: 0, 1, ..., 7.
SonarSequence defaultSonarSequence();

/// Why `sequence` is not a valid firing sequence ("" when it is): empty, longer than
/// kMaxSonarSequence, or a number outside 0..7.
std::string sonarSequenceError(const SonarSequence& sequence);

/// "[0, 1, 2]" for messages and the run summary.
std::string formatSonarSequence(const SonarSequence& sequence);

}  // namespace p3dx::robot
