// HugePageAllocator's memory: chunks and own mappings from mmap, advised MADV_HUGEPAGE.
#include "common/huge_page_allocator.h"

#include <atomic>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <string_view>

#if defined(__SANITIZE_ADDRESS__)
#define UGVR_HUGE_PAGES_PLAIN_NEW 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define UGVR_HUGE_PAGES_PLAIN_NEW 1
#endif
#endif
#if !defined(__linux__)
#define UGVR_HUGE_PAGES_PLAIN_NEW 1
#endif

#ifndef UGVR_HUGE_PAGES_PLAIN_NEW
#include <sys/mman.h>
#endif

namespace ugvr {

long freePageReportingOrder() {
    // Linux: -1 (as unsigned) until a device that reports free pages registers.
    std::ifstream in("/sys/module/page_reporting/parameters/page_reporting_order");
    long long order = -1;
    if (!(in >> order) || order < 0 || order > 64) return -1;
    return static_cast<long>(order);
}

bool hugePagesWantedFor(const char* setting, long reportingOrder, bool streamed) {
    if (setting && std::string_view(setting) == "on") return true;
    if (setting && std::string_view(setting) == "off") return false;
    constexpr long kLargestBuddyOrder = 10;  // 4 MB: reporting beyond it never happens
    return !streamed || !(reportingOrder >= 0 && reportingOrder <= kLargestBuddyOrder);
}

bool hugePagesWanted(bool streamed) {
    static const char* setting = std::getenv("UGVR_HUGE_PAGES");
    static const long order = freePageReportingOrder();
    return hugePagesWantedFor(setting, order, streamed);
}

#ifdef UGVR_HUGE_PAGES_PLAIN_NEW

void* allocateHugePaged(std::size_t bytes, std::size_t alignment) {
    return ::operator new(bytes, std::align_val_t{alignment});
}
void releaseHugePaged(void* p, std::size_t /*bytes*/, std::size_t alignment) noexcept {
    ::operator delete(p, std::align_val_t{alignment});  // unsized: clang has sized delete only on request
}

#else

namespace {

constexpr std::size_t kHugePage = std::size_t{2} << 20;
constexpr std::size_t kChunk = std::size_t{32} << 20;
constexpr std::size_t kChunkHeader = 64;  // the chunk's count of live allocations, on a cache line of its own

constexpr std::size_t roundUp(std::size_t n, std::size_t to) { return (n + to - 1) / to * to; }

// `bytes` (a multiple of kHugePage) at an address aligned to `alignment` (a multiple of it too), advised for huge
// pages: the over-mapped head and tail are given back.
char* mapAligned(std::size_t bytes, std::size_t alignment) {
    void* raw = ::mmap(nullptr, bytes + alignment, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (raw == MAP_FAILED) throw std::bad_alloc();
    const auto base = reinterpret_cast<std::uintptr_t>(raw);
    const std::uintptr_t start = roundUp(base, alignment);
    if (start > base) ::munmap(raw, start - base);
    const std::uintptr_t tail = base + bytes + alignment - (start + bytes);
    if (tail > 0) ::munmap(reinterpret_cast<void*>(start + bytes), tail);
#ifdef MADV_HUGEPAGE
    // Advice: without THP, ordinary pages.
    (void)::madvise(reinterpret_cast<void*>(start), bytes, hugePagesWanted(false) ? MADV_HUGEPAGE : MADV_NOHUGEPAGE);
#endif
    return reinterpret_cast<char*>(start);
}

std::atomic<std::size_t>& liveIn(char* chunk) { return *reinterpret_cast<std::atomic<std::size_t>*>(chunk); }

// One count per live allocation in the chunk, and one while it is a thread's current chunk.
void dropReference(char* chunk) noexcept {
    if (liveIn(chunk).fetch_sub(1, std::memory_order_acq_rel) == 1) ::munmap(chunk, kChunk);
}

struct CurrentChunk {
    char* chunk = nullptr;
    std::size_t used = 0;
    CurrentChunk() = default;
    CurrentChunk(const CurrentChunk&) = delete;
    CurrentChunk& operator=(const CurrentChunk&) = delete;
    ~CurrentChunk() {  // the thread ends: its chunk lives on while arrays in it do
        if (chunk) dropReference(chunk);
        chunk = nullptr;
    }
};
thread_local CurrentChunk current;

void* carve(std::size_t bytes, std::size_t alignment) {
    std::size_t at = roundUp(current.used, alignment);
    if (!current.chunk || at + bytes > kChunk) {
        char* fresh = mapAligned(kChunk, kChunk);
        ::new (fresh) std::atomic<std::size_t>(1);
        if (current.chunk) dropReference(current.chunk);
        current.chunk = fresh;
        at = roundUp(kChunkHeader, alignment);
    }
    current.used = at + bytes;
    liveIn(current.chunk).fetch_add(1, std::memory_order_relaxed);
    return current.chunk + at;
}

} // namespace

void* allocateHugePaged(std::size_t bytes, std::size_t alignment) {
    if (bytes >= kHugePageOwnMapping) return mapAligned(roundUp(bytes, kHugePage), kHugePage);
    return carve(bytes == 0 ? 1 : bytes, alignment);
}

void releaseHugePaged(void* p, std::size_t bytes, std::size_t /*alignment*/) noexcept {
    if (!p) return;
    if (bytes >= kHugePageOwnMapping) {
        ::munmap(p, roundUp(bytes, kHugePage));
        return;
    }
    const auto chunk = reinterpret_cast<std::uintptr_t>(p) & ~(std::uintptr_t{kChunk} - 1);
    dropReference(reinterpret_cast<char*>(chunk));
}

#endif

} // namespace ugvr
