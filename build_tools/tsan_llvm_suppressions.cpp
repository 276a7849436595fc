// build_tools/tsan_llvm_suppressions.cpp — ThreadSanitizer builds only: reports whose stacks run
// through the uninstrumented LLVM and clang libraries of the in-process compile path are not
// tileshade's to fix and are invisible synchronisation to TSan (docs/permutation_build.md).
extern "C" const char* __tsan_default_suppressions() {
  return "race:libLLVM.so.19.1\n"
         "race:libclang-cpp.so.19.1\n";
}
