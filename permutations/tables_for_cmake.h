/* permutations/tables_for_cmake.h — features.def and kernel_isas.def expanded into CMake commands.
 * The top-level CMakeLists.txt runs the C preprocessor on this file at configure time and includes
 * the result, so CMake's define and ISA lists come from the same rows as the C++ tables. */
#define PERM_FEATURE(Name, Bit, Macro, Kind, Group, MaterialId, Weight, Live, Else, Desc) tileshade_feature_row(Macro Kind)
#include "permutations/features.def"
#define KERNEL_ISA(Enum, name, Id, March, CpuCheck, Preference, Desc) tileshade_isa_row(name March)
#include "permutations/kernel_isas.def"
