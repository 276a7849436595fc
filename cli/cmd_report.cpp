// cli/cmd_report.cpp — `tileshade report A.stats.json B.stats.json`: which subtiles changed key,
// kernel or cost between two recorded frames.
#include <cstdlib>
#include <iostream>

#include "cli/commands.h"
#include "cli/frame_diff.h"
#include "scene/atomic_file.h"

namespace tileshade::cli {

int runReport(const Argv& argv) {
  CommandSpec spec{
      "report",
      "tileshade report A.stats.json B.stats.json [--threshold F] [--min-ns N] [--limit N] [--json]",
      "Compares two frames recorded with `tileshade render --record --stats FILE` (same size),\n"
      "subtile by subtile: how many changed permutation key, kernel run or cost, the key\n"
      "transitions, and a list of the changed subtiles. Exit status 0 when compared, 1 on error.",
      {{"threshold", "F", "relative cost change that counts (default 0.5)"},
       {"min-ns", "N", "absolute cost change that counts, ns (default 2000)"},
       {"limit", "N", "list at most N transitions and subtiles (default 20)"},
       {"json", "", "print the whole comparison as JSON"}},
      2,
      2};
  Arguments args;
  if (int rc = handleParse(spec, args, argv); rc >= 0) return rc;
  std::string err;
  nlohmann::json j[2];
  for (int i = 0; i < 2; ++i) {
    const std::string& path = args.positionals()[size_t(i)];
    std::string text;
    if (!readFileBytes(path, size_t(256) << 20, &text, &err)) return fail("report", err);
    j[i] = nlohmann::json::parse(text, nullptr, false);
    if (j[i].is_discarded()) return fail("report", path + ": not valid JSON");
  }
  const std::string t = args.get("threshold", "0.5");
  char* end = nullptr;
  const double threshold = std::strtod(t.c_str(), &end);
  if (t.empty() || *end != '\0' || !(threshold >= 0.0 && threshold <= 1.0))
    return fail("report", "option --threshold: expected a fraction in [0, 1], got '" + t + "'");
  long long min_ns, limit;
  if (!args.getInt("min-ns", 0, 1LL << 40, 2000, &min_ns, &err)) return fail("report", err);
  if (!args.getInt("limit", 0, 1LL << 30, 20, &limit, &err)) return fail("report", err);
  FrameDiff d;
  if (!diffRecordedFrames(j[0], args.positionals()[0], j[1], args.positionals()[1], threshold, uint64_t(min_ns), &d, &err))
    return fail("report", err);
  std::cout << (args.has("json") ? frameDiffJson(d).dump(2) + "\n" : frameDiffText(d, size_t(limit)));
  return 0;
}

}  // namespace tileshade::cli
