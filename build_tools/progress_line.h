// build_tools/progress_line.h — the "[done/total] N failed, 12.3 s elapsed, ~4.5 s left" line of
// both build runners (ninja's and the in-process pool's).
#pragma once
#include <cstddef>
#include <cstdio>
#include <string>

namespace tileshade::build {

inline std::string formatSeconds(double s) {
  char buf[32];
  if (s < 60) std::snprintf(buf, sizeof buf, "%.1f s", s);
  else std::snprintf(buf, sizeof buf, "%dm%02ds", int(s) / 60, int(s) % 60);
  return buf;
}

/// The estimate of what is left is omitted before the first finished blob and after the last.
inline std::string progressLine(size_t finished, size_t total, size_t failed, double elapsed_s) {
  std::string line = "[" + std::to_string(finished) + "/" + std::to_string(total) + "] ";
  if (failed) line += std::to_string(failed) + " failed, ";
  line += formatSeconds(elapsed_s) + " elapsed";
  if (finished > 0 && finished < total)
    line += ", ~" + formatSeconds(elapsed_s / double(finished) * double(total - finished)) + " left";
  return line;
}

}  // namespace tileshade::build
