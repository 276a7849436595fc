// permutations/contracts.h — TS_ASSERT (always checked) and TS_DASSERT (checked in the sanitizer and
// debug builds, free in Release) for contracts between units: a violated contract is a bug in
// tileshade, never bad input (bad input gets an error message and an exit code, see README).
#pragma once
#include <cstdio>
#include <cstdlib>

namespace tileshade::contracts_detail {
[[noreturn]] inline void fail(const char* condition, const char* file, int line, const char* function) {
  std::fprintf(stderr, "tileshade: internal error: contract '%s' violated at %s:%d (%s)\n", condition, file, line,
               function);
  std::fflush(stderr);
  std::abort();
}
}  // namespace tileshade::contracts_detail

/// Checked in every build: for contracts whose check costs nothing next to the work it guards.
#define TS_ASSERT(condition)                                                                   \
  ((condition) ? static_cast<void>(0)                                                          \
               : ::tileshade::contracts_detail::fail(#condition, __FILE__, __LINE__, __func__))

/// Checked when TILESHADE_CHECK_CONTRACTS is 1 (sanitizer and Debug builds; CMake sets it):
/// for contracts on hot paths (per subtile, per light).
#if TILESHADE_CHECK_CONTRACTS
#define TS_DASSERT(condition) TS_ASSERT(condition)
#else
#define TS_DASSERT(condition) static_cast<void>(sizeof((condition) ? 1 : 0))
#endif
