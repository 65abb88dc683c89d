#pragma once
// An allocator for the large arrays of a BVH build. Every first touch of a 4 KiB page is a page
// fault, and on virtual machines a fault costs microseconds: building over a million triangles
// touched about 150 MB and spent most of its time faulting. Blocks of 2 MiB and more are
// mapped 2 MiB-aligned and marked for transparent huge pages (madvise), so a fault maps 2 MiB at
// a time where the kernel allows it (Linux's "madvise" and "always" THP modes); elsewhere it is
// plain memory.

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <new>
#include <utility>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace kousen {

template <class T>
struct HugePageAllocator {
  using value_type = T;
  static constexpr size_t kHugePage = size_t(2) << 20;

  HugePageAllocator() = default;
  template <class U>
  HugePageAllocator(const HugePageAllocator<U>&) {}

  T* allocate(size_t n) {
    if (n > size_t(-1) / sizeof(T)) throw std::bad_array_new_length();
    const size_t bytes = n * sizeof(T);
    if (bytes < kHugePage) {  // over-aligned types (SIMD nodes) keep their alignment
      constexpr size_t align =
          alignof(T) > alignof(std::max_align_t) ? alignof(T) : alignof(std::max_align_t);
      if (void* p = std::aligned_alloc(align, (bytes + align) / align * align))
        return static_cast<T*>(p);
      throw std::bad_alloc();
    }
    const size_t rounded = (bytes + kHugePage - 1) / kHugePage * kHugePage;
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    // Mapped directly (and unmapped on release): the C library keeps freed blocks of this size
    // for reuse, so a process that builds several trees in turn would keep them all resident.
    void* mapped = mmap(nullptr, rounded + kHugePage, PROT_READ | PROT_WRITE,
                        MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (mapped == MAP_FAILED) throw std::bad_alloc();
    char* const start = static_cast<char*>(mapped);
    char* const p =
        start + (kHugePage - reinterpret_cast<uintptr_t>(start) % kHugePage) % kHugePage;
    if (p > start) munmap(start, size_t(p - start));
    if (p + rounded < start + rounded + kHugePage)
      munmap(p + rounded, size_t(start + rounded + kHugePage - (p + rounded)));
    madvise(p, rounded, MADV_HUGEPAGE);  // advice only: a refusal leaves ordinary pages
#else
    void* p = std::aligned_alloc(kHugePage, rounded);
    if (!p) throw std::bad_alloc();
#endif
    return reinterpret_cast<T*>(p);
  }
  void deallocate(T* p, size_t n) {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    if (n * sizeof(T) >= kHugePage) {
      munmap(p, (n * sizeof(T) + kHugePage - 1) / kHugePage * kHugePage);
      return;
    }
#endif
    std::free(p);
  }
  // Elements made without a value are default-initialized, not zeroed: for plain types the
  // vector then leaves the memory untouched, so a parallel fill makes the first touch (and
  // takes the page faults) on every worker instead of a serial memset.
  template <class U>
  void construct(U* p) {
    ::new (static_cast<void*>(p)) U;
  }
  template <class U, class... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }

  template <class U>
  bool operator==(const HugePageAllocator<U>&) const {
    return true;
  }
};

}  // namespace kousen
