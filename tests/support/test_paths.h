// tests/support/test_paths.h — where tests find the shared data and a scratch directory.
#pragma once
#include <string>

namespace tileshade::test {

/// ../shared/data relative to the project root (read-only third-party files).
std::string sharedDataDir();
/// Prints "SKIPPED: <reason>" (CTest's SKIP_REGULAR_EXPRESSION for the Catch2 tests turns this into
/// a skipped test; Catch2 v2 has no SKIP of its own). The caller returns right after.
void skipTest(const std::string& reason);
/// Lines of /proc/self/maps whose permissions are both writable and executable (empty = W^X holds).
std::string writableExecutableMappings();

/// A fresh, empty directory under the build tree for this test's outputs (unique per process).
std::string scratchDir(const std::string& name);

}  // namespace tileshade::test
