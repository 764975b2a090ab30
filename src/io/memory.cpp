#include "p3dx/io/memory.hpp"

#include <sys/mman.h>

#include <cstdint>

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

}  // namespace p3dx::io
