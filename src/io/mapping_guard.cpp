// See mapping_guard.h. The handler may run on any thread at any moment, so the slots are read with atomics
// alone (no lock, no allocation): a slot is claimed through `used`, its range published by storing `begin` last
// and withdrawn by clearing `begin` first.
#include "io/mapping_guard.h"

#include <signal.h>
#include <sys/mman.h>
#include <unistd.h>

#include <atomic>
#include <cstdint>
#include <mutex>

namespace ugvr::io {

namespace {

struct Slot {
    std::atomic<bool> used{false};
    std::atomic<std::uintptr_t> begin{0}, end{0};
    std::atomic<bool> truncated{false};
};

// A .pvtu's pieces are all mapped at once: room for many; past this, files are read instead.
constexpr int kSlots = 4096;
Slot slots[kSlots];
std::atomic<int> slotsInUse{0};  // one past the highest slot ever claimed
std::uintptr_t pageSize = 4096;
struct sigaction before {};

// Maps zero pages over the guarded mapping that holds `addr` from its page on; false if none holds it.
bool zeroVanishedPages(std::uintptr_t addr) {
    const int n = slotsInUse.load(std::memory_order_acquire);
    for (int k = 0; k < n; ++k) {
        Slot& s = slots[k];
        const std::uintptr_t b = s.begin.load(std::memory_order_acquire), e = s.end.load(std::memory_order_acquire);
        if (b == 0 || addr < b || addr >= e) continue;
        const std::uintptr_t page = addr & ~(pageSize - 1);
        void* p = ::mmap(reinterpret_cast<void*>(page), e - page, PROT_READ, MAP_PRIVATE | MAP_ANONYMOUS | MAP_FIXED, -1, 0);
        if (p == MAP_FAILED) return false;
        s.truncated.store(true, std::memory_order_release);
        return true;
    }
    return false;
}

void onSigbus(int sig, siginfo_t* info, void* context) {
    // A hardware fault (si_code > 0) inside a guarded mapping: the faulting read runs again, on zeros.
    if (info && info->si_code > 0 && zeroVanishedPages(reinterpret_cast<std::uintptr_t>(info->si_addr))) return;
    if ((before.sa_flags & SA_SIGINFO) && before.sa_sigaction) {
        before.sa_sigaction(sig, info, context);
        return;
    }
    if (before.sa_handler != SIG_DFL && before.sa_handler != SIG_IGN) {
        before.sa_handler(sig);
        return;
    }
    // As without the guard: the default action, on the faulting access again (or at once for a sent signal).
    ::signal(SIGBUS, SIG_DFL);
    if (!info || info->si_code <= 0) ::raise(SIGBUS);
}

void installHandler() {
    if (const long p = ::sysconf(_SC_PAGE_SIZE); p > 0) pageSize = static_cast<std::uintptr_t>(p);
    struct sigaction action {};
    action.sa_sigaction = onSigbus;
    action.sa_flags = SA_SIGINFO | SA_RESTART;
    sigemptyset(&action.sa_mask);
    ::sigaction(SIGBUS, &action, &before);
}

} // namespace

int guardMapping(const void* base, std::size_t size) {
    static std::once_flag installed;
    std::call_once(installed, installHandler);
    for (int k = 0; k < kSlots; ++k) {
        bool expected = false;
        if (!slots[k].used.compare_exchange_strong(expected, true, std::memory_order_acq_rel)) continue;
        int seen = slotsInUse.load(std::memory_order_relaxed);
        while (seen < k + 1 && !slotsInUse.compare_exchange_weak(seen, k + 1, std::memory_order_release)) {
        }
        const auto b = reinterpret_cast<std::uintptr_t>(base);
        slots[k].truncated.store(false, std::memory_order_relaxed);
        slots[k].end.store(b + size, std::memory_order_relaxed);
        slots[k].begin.store(b, std::memory_order_release);
        return k;
    }
    return -1;
}

bool mappingTruncated(int slot) { return slot >= 0 && slots[slot].truncated.load(std::memory_order_acquire); }

void unguardMapping(int slot) {
    if (slot < 0) return;
    slots[slot].begin.store(0, std::memory_order_release);
    slots[slot].end.store(0, std::memory_order_release);
    slots[slot].used.store(false, std::memory_order_release);
}

} // namespace ugvr::io
