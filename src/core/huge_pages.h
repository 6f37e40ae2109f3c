// An allocator for the few very large arrays (an index's packed signatures): blocks of 2 MB and
// more are mapped directly and advised to use transparent huge pages, because first-touch page
// faults dominate filling such arrays on virtual machines (measured in bench_index: 200 MB zeroed
// in 2.6 s with 4 KB pages, 0.5 s with huge pages, on the project's 2-core VM). Smaller blocks
// come from operator new.
#pragma once

#include <sys/mman.h>
#include <cstddef>
#include <new>

namespace topomatch {

template <class T>
struct HugePageAllocator {
  using value_type = T;
  static constexpr size_t kThreshold = size_t(2) << 20;

  HugePageAllocator() = default;
  template <class U>
  HugePageAllocator(const HugePageAllocator<U>&) {}

  T* allocate(size_t n) {
    if (n > static_cast<size_t>(-1) / sizeof(T)) throw std::bad_alloc();
    const size_t bytes = n * sizeof(T);
    if (bytes < kThreshold) return static_cast<T*>(::operator new(bytes));
    void* p = ::mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (p == MAP_FAILED) throw std::bad_alloc();
#ifdef MADV_HUGEPAGE
    ::madvise(p, bytes, MADV_HUGEPAGE);  // advice only: without THP the mapping works as usual
#endif
    return static_cast<T*>(p);
  }
  void deallocate(T* p, size_t n) {
    const size_t bytes = n * sizeof(T);
    if (bytes < kThreshold) {
      ::operator delete(p);
    } else {
      ::munmap(p, bytes);
    }
  }
  template <class U>
  bool operator==(const HugePageAllocator<U>&) const {
    return true;
  }
  template <class U>
  bool operator!=(const HugePageAllocator<U>&) const {
    return false;
  }
};

}  // namespace topomatch
