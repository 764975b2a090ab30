#pragma once
/// @file
/// Large buffers on huge pages. A fresh page costs a fault when first touched; on this
/// project's virtual machines a fault of a 4 KiB page costs microseconds, so a 16 MB map read
/// into 4 KiB pages spends more time faulting than reading (docs/performance.md). Transparent
/// huge pages (Linux, where enabled "always" or "madvise") take one fault per 2 MiB.

#include <cstddef>
#include <vector>

namespace p3dx::io {

/// Asks the kernel to back the whole 2 MiB pages inside [data, data + bytes) with huge pages
/// (madvise MADV_HUGEPAGE). Best effort: nothing happens where unsupported or too small.
void adviseHugePages(void* data, std::size_t bytes) noexcept;

/// Reserves room for `n` elements in an empty vector and advises huge pages for it, before any
/// of it is touched: the vector's later resize or assign faults in 2 MiB pages.
template <typename T>
void reserveHuge(std::vector<T>& v, std::size_t n) {
  v.reserve(n);
  adviseHugePages(v.data(), v.capacity() * sizeof(T));
}

}  // namespace p3dx::io
