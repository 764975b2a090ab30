// libFuzzer target: the waypoints file reader (p3plan, p3dxd) on arbitrary file content.
// Properties: the only exception is std::runtime_error with a message naming the file, no
// crash / UB / leak; what is accepted holds 2 to kMaxWaypoints finite points.
#include <sys/mman.h>
#include <unistd.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "p3dx/mission/waypoints.hpp"

namespace {

void check(bool ok) {
  if (!ok) std::abort();
}

int memoryFile() {
  static const int fd = memfd_create("p3dx_waypoints_fuzz", 0);
  check(fd >= 0);
  return fd;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const int fd = memoryFile();
  check(ftruncate(fd, 0) == 0);
  check(pwrite(fd, data, size, 0) == static_cast<ssize_t>(size));
  const std::string path = "/proc/self/fd/" + std::to_string(fd);
  try {
    const auto points = p3dx::mission::readWaypoints(path);
    check(points.size() >= 2 && points.size() <= p3dx::mission::kMaxWaypoints);
    for (const auto& p : points) check(std::isfinite(p.x()) && std::isfinite(p.y()));
  } catch (const std::runtime_error& e) {
    check(std::string(e.what()).rfind(path, 0) == 0);
  }
  return 0;
}
