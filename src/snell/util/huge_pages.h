// An allocator for large arrays (the film's sums, the accelerators' primitives, nodes
// and build records): blocks of 4 MiB and more
// are aligned to 2 MiB and advised to the kernel as transparent huge pages, so that
// filling a 1920x1440 film takes a few hundred page faults instead of 46,000 (on this
// machine the faults cost more than the render of a simple scene). Smaller blocks, and
// systems without madvise, use the ordinary heap.
#pragma once

#include <cstddef>
#include <cstdlib>
#include <new>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace snell {

template <class T>
struct HugePageAllocator {
    using value_type = T;
    static constexpr size_t kHuge = size_t(2) << 20;
    HugePageAllocator() = default;
    template <class U>
    HugePageAllocator(const HugePageAllocator<U>&) {}

    T* allocate(size_t n) {
        size_t bytes = n * sizeof(T);
        if (bytes >= 2 * kHuge) {
            size_t rounded = (bytes + kHuge - 1) / kHuge * kHuge;
            if (void* p = std::aligned_alloc(kHuge, rounded)) {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
                madvise(p, rounded, MADV_HUGEPAGE);  // advice only: failure is harmless
#endif
                return static_cast<T*>(p);
            }
            throw std::bad_alloc();
        }
        // Over-aligned types (the BVH's 64-byte nodes, read by aligned vector loads)
        // keep their alignment in small blocks too.
        constexpr size_t align = alignof(T) > alignof(std::max_align_t)
                                     ? alignof(T)
                                     : alignof(std::max_align_t);
        size_t rounded = bytes > 0 ? (bytes + align - 1) / align * align : align;
        if (void* p = std::aligned_alloc(align, rounded)) return static_cast<T*>(p);
        throw std::bad_alloc();
    }
    void deallocate(T* p, size_t) { std::free(p); }
    template <class U>
    bool operator==(const HugePageAllocator<U>&) const {
        return true;
    }
};

// A vector whose large blocks are huge pages: for arrays of many megabytes that are
// written once through (a 10-million-triangle BVH's build touches 2.5 GB of them).
template <class T>
using HugeVector = std::vector<T, HugePageAllocator<T>>;

}  // namespace snell
