// permutations/kernel_isa.h — the kernel ISAs of kernel_isas.def: names, parsing, CPU support, dispatch order.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace tileshade {

/// Kernel instruction sets, one per row of permutations/kernel_isas.def. Stable numbers: recorded in blobs.
enum class KernelIsa : uint8_t {
#define KERNEL_ISA(Enum, name, Id, March, CpuCheck, Preference, Desc) Enum = Id,
#include "permutations/kernel_isas.def"
};

/// Every ISA of the table, most preferred first (the order dispatch tries them in).
const std::vector<KernelIsa>& kernelIsasByPreference();
/// True when `id` (a blob header's ISA field) names a row of the table.
bool isKnownIsaId(uint32_t id);

const char* isaName(KernelIsa isa);            ///< "avx2", "avx512"
const char* isaMarch(KernelIsa isa);           ///< "x86-64-v3", "x86-64-v4"
const char* isaDescription(KernelIsa isa);     ///< what the CPU must support
bool parseIsa(const std::string& name, KernelIsa* out);  ///< by name or by -march
/// "avx2, avx512" (table order), for help texts and errors.
std::string isaNameList();
/// True when the CPU and OS support every instruction the ISA's kernels may use (the row's CpuCheck).
bool cpuSupports(KernelIsa isa);
/// The most preferred ISA this CPU runs (the least preferred row is the floor of the host build).
KernelIsa bestCpuIsa();

}  // namespace tileshade
