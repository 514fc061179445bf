// The qemu fault behind the AVX2 integration kernel's wrong results under Debian 12's qemu-user 7.2 (docs/kernels.md,
// "On a processor without AVX-512"): an AVX2 gather whose VSIB index register is xmm4/ymm4 (index field 100b, VEX.X
// clear) loads base + displacement into every lane, as if there were no index, the meaning 100b has in a plain SIB
// byte. Every other index register, ymm12 (the same field with VEX.X set) included, gives the right lanes, and so do
// the processor itself and valgrind.
//   g++ -O1 -mavx2 -o /tmp/vsib scripts/qemu-vsib-index4.cpp && /tmp/vsib && qemu-x86_64 -cpu max /tmp/vsib
// Native: every line "ok", exit 0. qemu 7.2: the index ymm4 / xmm4 lines "WRONG" (0 0 0 0: mem[0] in each lane), exit 1.
#include <cstdint>
#include <cstdio>

alignas(32) static double mem[64];
alignas(32) static const std::int64_t qwordIndex[4] = {3, 7, 1, 12};
alignas(32) static const std::int32_t dwordIndex[4] = {3, 7, 1, 12};
alignas(32) static double out[4];
static int wrong = 0;

static void report(const char* what) {
    const bool ok = out[0] == 3 && out[1] == 7 && out[2] == 1 && out[3] == 12;
    wrong += !ok;
    std::printf("%-40s %g %g %g %g   %s\n", what, out[0], out[1], out[2], out[3], ok ? "ok" : "WRONG");
}

// vgatherqpd with index ymmI, destination ymmD, mask ymmM (all lanes enabled).
#define QPD(I, D, M)                                                                                                   \
    asm volatile("vmovdqa (%1), %%ymm" #I "\n\tvpcmpeqd %%ymm" #M ", %%ymm" #M ", %%ymm" #M "\n\t"                      \
                 "vgatherqpd %%ymm" #M ", (%0,%%ymm" #I ",8), %%ymm" #D "\n\tvmovupd %%ymm" #D ", (%2)"                 \
                 :                                                                                                      \
                 : "r"(mem), "r"(qwordIndex), "r"(out)                                                                  \
                 : "memory", "xmm" #I, "xmm" #D, "xmm" #M);                                                             \
    report("vgatherqpd index ymm" #I " dest ymm" #D " mask ymm" #M);
// vgatherdpd with index xmmI.
#define DPD(I, D, M)                                                                                                   \
    asm volatile("vmovdqa (%1), %%xmm" #I "\n\tvpcmpeqd %%ymm" #M ", %%ymm" #M ", %%ymm" #M "\n\t"                      \
                 "vgatherdpd %%ymm" #M ", (%0,%%xmm" #I ",8), %%ymm" #D "\n\tvmovupd %%ymm" #D ", (%2)"                 \
                 :                                                                                                      \
                 : "r"(mem), "r"(dwordIndex), "r"(out)                                                                  \
                 : "memory", "xmm" #I, "xmm" #D, "xmm" #M);                                                             \
    report("vgatherdpd index xmm" #I " dest ymm" #D " mask ymm" #M);

int main() {
    for (int i = 0; i < 64; ++i) mem[i] = i;
    QPD(0, 1, 2) QPD(3, 0, 1) QPD(4, 0, 1) QPD(4, 12, 13) QPD(5, 0, 1) QPD(12, 0, 1) QPD(15, 0, 1)
    DPD(3, 0, 1) DPD(4, 0, 1) DPD(12, 0, 1) DPD(15, 0, 1)
    return wrong ? 1 : 0;
}
