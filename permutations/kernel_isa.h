// permutations/kernel_isa.h — which kernel ISAs this CPU runs (cpuid + xgetbv), and their names.
#pragma once
#include <cstdint>
#include <string>

namespace tileshade {

/// Kernel instruction sets, best last. Stable numbers: recorded in blobs.
enum class KernelIsa : uint8_t { Avx2 = 1, Avx512 = 2 };

const char* isaName(KernelIsa isa);            ///< "avx2", "avx512"
const char* isaMarch(KernelIsa isa);           ///< "x86-64-v3", "x86-64-v4"
bool parseIsa(const std::string& name, KernelIsa* out);
/// True when the CPU and OS support every instruction the ISA's kernels may use
/// (x86-64-v3: AVX2, FMA, F16C, BMI1/2, MOVBE, LZCNT; x86-64-v4 adds AVX-512 F/BW/CD/DQ/VL and
/// the OS saving ZMM state).
bool cpuSupports(KernelIsa isa);
/// The best ISA this CPU runs (Avx2 is the floor of the host build itself).
KernelIsa bestCpuIsa();

}  // namespace tileshade
