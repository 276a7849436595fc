// build_tools/main_guard.h — the top-level guard of every executable's main: no exception,
// bad_alloc or std::terminate ever ends the process without a one-line message (exit 1).
#pragma once
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <new>
#include <string>

#include "scene/printable_text.h"

namespace tileshade {

namespace main_guard_detail {
inline const char*& programName() {
  static const char* name = "tileshade";
  return name;
}
inline void report(const std::string& what) {
  std::fprintf(stderr, "%s: %s\n", programName(), printableText(what).c_str());
  std::fflush(stderr);
}
/// Describes the exception being handled (or "unknown exception").
inline std::string describeCurrent() {
  try {
    throw;
  } catch (const std::bad_alloc&) {
    return "out of memory";
  } catch (const std::exception& e) {
    return std::string("internal error: ") + e.what();
  } catch (...) {
    return "internal error: unknown exception";
  }
}
[[noreturn]] inline void onTerminate() {
  // Reached by an exception escaping a thread, or a noexcept violation: still one message, exit 1.
  report(std::current_exception() ? describeCurrent() : "internal error: std::terminate called");
  std::_Exit(1);
}
}  // namespace main_guard_detail

/// Runs body() and returns its exit code; an exception escaping it prints
/// "<program>: internal error: <what>" (or "<program>: out of memory") and returns 1.
template <typename Body>
int runGuardedMain(const char* program, Body&& body) {
  main_guard_detail::programName() = program;
  std::set_terminate(main_guard_detail::onTerminate);
  try {
    return body();
  } catch (...) {
    main_guard_detail::report(main_guard_detail::describeCurrent());
    return 1;
  }
}

}  // namespace tileshade
