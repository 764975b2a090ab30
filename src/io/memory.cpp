#include "p3dx/io/memory.hpp"

#include <sys/mman.h>

#include <cstdint>
#include <cstdio>
#include <cstring>

namespace p3dx::io {

void adviseHugePages(void* data, std::size_t bytes) noexcept {
  constexpr std::uintptr_t kHuge = 2u * 1024u * 1024u;
  const auto begin = reinterpret_cast<std::uintptr_t>(data);
  const std::uintptr_t first = (begin + kHuge - 1) & ~(kHuge - 1);
  const std::uintptr_t last = (begin + bytes) & ~(kHuge - 1);
  if (data == nullptr || last <= first) return;
#ifdef MADV_HUGEPAGE
  ::madvise(reinterpret_cast<void*>(first), last - first, MADV_HUGEPAGE);
#endif
}

namespace {
constexpr std::size_t kHugeBytes = 2u * 1024u * 1024u;
std::size_t hugeRounded(std::size_t bytes) {
  return (bytes + kHugeBytes - 1) & ~(kHugeBytes - 1);
}
}  // namespace

void* allocateHugeAligned(std::size_t bytes) noexcept {
  if (bytes == 0) return nullptr;
  const std::size_t size = hugeRounded(bytes);
  // A mapping one huge page longer than needed, trimmed to the aligned part.
  void* raw = ::mmap(nullptr, size + kHugeBytes, PROT_READ | PROT_WRITE,
                     MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (raw == MAP_FAILED) return nullptr;
  const auto begin = reinterpret_cast<std::uintptr_t>(raw);
  const std::uintptr_t aligned = (begin + kHugeBytes - 1) & ~(kHugeBytes - 1);
  if (aligned > begin) ::munmap(raw, aligned - begin);
  const std::uintptr_t end = begin + size + kHugeBytes;
  if (end > aligned + size) ::munmap(reinterpret_cast<void*>(aligned + size), end - aligned - size);
#ifdef MADV_HUGEPAGE
  ::madvise(reinterpret_cast<void*>(aligned), size, MADV_HUGEPAGE);
#endif
  return reinterpret_cast<void*>(aligned);
}

void releaseHugeAligned(void* p, std::size_t bytes) noexcept {
  if (p != nullptr) ::munmap(p, hugeRounded(bytes));
}

std::size_t peakResidentBytes() noexcept {
  std::FILE* f = std::fopen("/proc/self/status", "r");
  if (f == nullptr) return 0;
  std::size_t kib = 0;
  char line[256];
  while (std::fgets(line, sizeof line, f) != nullptr) {
    unsigned long long v = 0;
    if (std::sscanf(line, "VmHWM: %llu kB", &v) == 1) {
      kib = static_cast<std::size_t>(v);
      break;
    }
  }
  std::fclose(f);
  return kib * 1024u;
}

}  // namespace p3dx::io
