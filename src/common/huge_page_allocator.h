#pragma once
// Memory for the big arrays built once and read many times (the partition's cell blocks, its centroid order and
// face tables), backed by transparent huge pages where the kernel offers them: the first touch of fresh memory
// then costs one page fault per 2 MB instead of one per 4 KB (in a VM a fault can cost several microseconds,
// a third of preprocessing a 26 M-tetrahedron mesh). Elements are default-initialised on resize, as these
// buffers are written in full right after (often on all threads): a value-initialising resize zeroes every page
// first, on one thread.
//
// Requests of kHugePageOwnMapping bytes and more get a mapping of their own (given back when freed); smaller ones
// are carved one after another from a calling thread's current 32 MB chunk, which is given back when the last
// allocation in it is freed. Freed small allocations are not reused: this allocator is for arrays sized once
// (a vector grown by doubling leaves its old buffers as holes until its chunk goes). Where huge pages are
// unavailable (THP off, other systems) the memory is ordinary pages; under AddressSanitizer every request goes
// to operator new, so that its checks see each array.
#include <cstddef>
#include <memory>
#include <new>
#include <utility>
#include <vector>

namespace ugvr {

inline constexpr std::size_t kHugePageOwnMapping = std::size_t{4} << 20;

// Whether big arrays ask for huge pages: the environment's UGVR_HUGE_PAGES ("on" or "off") if set, else yes for
// the arrays read again and again at random (this allocator's: the cell blocks, read every frame, where huge pages
// spare the TLB), and for the arrays written once and read through once (`streamed`: the readers') yes unless the
// kernel reports free memory to a hypervisor at huge-page size or finer (free page reporting:
// page_reporting_order <= 10). Freed huge pages are then handed back to the host within seconds, and each one
// taken again is supplied anew by the host on its first touch, at several times what small pages cost there
// (docs/architecture.md, "Memory"). Decided once per process.
[[nodiscard]] bool hugePagesWanted(bool streamed);
// The decision, from the variable's value (null: unset) and the reporting order (negative: no reporting).
[[nodiscard]] bool hugePagesWantedFor(const char* setting, long reportingOrder, bool streamed);
// The kernel's free page reporting order, or -1 when it reports none (or does not say).
[[nodiscard]] long freePageReportingOrder();

// The allocator's two ends: bytes aligned to `alignment` (at most 4096), and their release (the same bytes).
[[nodiscard]] void* allocateHugePaged(std::size_t bytes, std::size_t alignment);
void releaseHugePaged(void* p, std::size_t bytes, std::size_t alignment) noexcept;

template <class T>
struct HugePageAllocator {
    using value_type = T;
    HugePageAllocator() = default;
    template <class U>
    HugePageAllocator(const HugePageAllocator<U>&) noexcept {}

    [[nodiscard]] T* allocate(std::size_t n) {
        if (n > std::size_t(-1) / sizeof(T)) throw std::bad_array_new_length();
        return static_cast<T*>(allocateHugePaged(n * sizeof(T), alignof(T)));
    }
    void deallocate(T* p, std::size_t n) noexcept { releaseHugePaged(p, n * sizeof(T), alignof(T)); }

    template <class U>
    void construct(U* p) noexcept(noexcept(::new (static_cast<void*>(p)) U)) {
        ::new (static_cast<void*>(p)) U;  // default-initialised: trivial elements left as they are
    }
    template <class U, class... Args>
    void construct(U* p, Args&&... args) {
        ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
    }
    template <class U>
    bool operator==(const HugePageAllocator<U>&) const noexcept { return true; }  // stateless: any frees any
};

// A vector on that allocator.
template <class T>
using HugePageVector = std::vector<T, HugePageAllocator<T>>;

} // namespace ugvr
