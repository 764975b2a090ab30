#pragma once
/// @file
/// Large buffers on huge pages. A fresh page costs a fault when first touched; on this
/// project's virtual machines a fault of a 4 KiB page costs microseconds, so a 16 MB map read
/// into 4 KiB pages spends more time faulting than reading (docs/performance.md). Transparent
/// huge pages (Linux, where enabled "always" or "madvise") take one fault per 2 MiB.

#include <cstddef>
#include <memory>
#include <new>
#include <type_traits>
#include <utility>
#include <vector>

namespace p3dx::io {

/// Asks the kernel to back the whole 2 MiB pages inside [data, data + bytes) with huge pages
/// (madvise MADV_HUGEPAGE). Best effort: nothing happens where unsupported or too small.
void adviseHugePages(void* data, std::size_t bytes) noexcept;

/// The process's peak resident memory (bytes) since it started its program (VmHWM of
/// /proc/self/status); 0 where unknown. Not getrusage's ru_maxrss, which also counts the
/// parent's memory when the process was started by vfork + exec (posix_spawn).
std::size_t peakResidentBytes() noexcept;

/// What the allocators below share: std::allocator's memory, construction that
/// default-initialises (leaves a trivial type uninitialised) where std::vector would
/// value-initialise, and rebinding to the allocator `Self` of another type.
template <typename T, template <typename> class Self>
struct DefaultInitAllocator : std::allocator<T> {
  template <typename U>
  struct rebind {
    using other = Self<U>;
  };
  template <typename U>
  void construct(U* p) noexcept(std::is_nothrow_default_constructible<U>::value) {
    ::new (static_cast<void*>(p)) U;
  }
  template <typename U, typename... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
};

/// std::allocator that default-initialises: for buffers that are written whole before being
/// read, resize() then costs no pass of zeros.
template <typename T>
struct UninitializedAllocator : DefaultInitAllocator<T, UninitializedAllocator> {
  UninitializedAllocator() = default;
  template <typename U>
  UninitializedAllocator(const UninitializedAllocator<U>&) noexcept {}
};

/// Memory for `bytes` on whole 2 MiB pages of their own, advised as huge pages (MADV_HUGEPAGE):
/// a buffer of a few MiB then costs one fault per 2 MiB, where reserveHuge leaves the unaligned
/// ends (and any buffer under 4 MiB) to 4 KiB faults. nullptr when the kernel refuses; free
/// with releaseHugeAligned(p, bytes).
void* allocateHugeAligned(std::size_t bytes) noexcept;
void releaseHugeAligned(void* p, std::size_t bytes) noexcept;

/// An allocator on allocateHugeAligned for buffers of at least 256 KiB (smaller ones from
/// std::allocator), default-initialising like UninitializedAllocator: for the few full-map
/// arrays a process builds once. @throws std::bad_alloc when the kernel has no memory.
template <typename T>
struct HugeAllocator : DefaultInitAllocator<T, HugeAllocator> {
  HugeAllocator() = default;
  template <typename U>
  HugeAllocator(const HugeAllocator<U>&) noexcept {}
  T* allocate(std::size_t n) {
    if (n * sizeof(T) < kMinBytes) return std::allocator<T>().allocate(n);
    void* p = allocateHugeAligned(n * sizeof(T));
    if (p == nullptr) throw std::bad_alloc();
    return static_cast<T*>(p);
  }
  void deallocate(T* p, std::size_t n) noexcept {
    if (n * sizeof(T) < kMinBytes) {
      std::allocator<T>().deallocate(p, n);
    } else {
      releaseHugeAligned(p, n * sizeof(T));
    }
  }
  static constexpr std::size_t kMinBytes = 256u * 1024u;
};

/// Reserves room for `n` elements in an empty vector and advises huge pages for it, before any
/// of it is touched: the vector's later resize or assign faults in 2 MiB pages.
template <typename T, typename A>
void reserveHuge(std::vector<T, A>& v, std::size_t n) {
  v.reserve(n);
  adviseHugePages(v.data(), v.capacity() * sizeof(T));
}

}  // namespace p3dx::io
