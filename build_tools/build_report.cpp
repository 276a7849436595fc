// build_tools/build_report.cpp — formats the funnel and the per-blob size and time figures.
#include "build_tools/build_report.h"

#include <algorithm>
#include <cstdio>

namespace tileshade::build {

namespace {

std::string line(const char* label, const std::string& value, const std::string& note = "") {
  char buf[256];
  std::snprintf(buf, sizeof buf, "  %-26s %10s%s%s\n", label, value.c_str(), note.empty() ? "" : "   ",
                note.c_str());
  return buf;
}

template <typename T>
std::string minMedMax(std::vector<T> v, const char* fmt) {
  if (v.empty()) return "-";
  std::sort(v.begin(), v.end());
  char buf[128];
  std::snprintf(buf, sizeof buf, fmt, double(v.front()), double(v[v.size() / 2]), double(v.back()));
  return buf;
}

}  // namespace

std::string formatReport(const BuildSummary& s) {
  const KeySelection& k = s.selection;
  size_t up_to_date = 0, cached = 0, compiled = 0;
  double cpu = 0;
  std::vector<double> compile_times;
  for (size_t i = 0; i < s.built.size(); ++i) {
    const BlobRecord& r = s.built[i];
    if (!s.ran[i]) ++up_to_date;
    else if (r.cached) ++cached;
    else {
      ++compiled;
      cpu += r.compile_seconds;
      compile_times.push_back(r.compile_seconds);
    }
  }
  std::string sources;
  auto src = [&sources](size_t n, const char* what) {
    if (n) sources += (sources.empty() ? "" : ", ") + std::to_string(n) + " " + what;
  };
  src(k.from_file, "from --keys");
  src(k.from_profile, "from --profile");
  src(k.from_all, "from --all");
  src(k.uber, "übershader");
  char note[160];
  std::string r = "permutation build report\n";
  std::snprintf(note, sizeof note, "(2^%d presence features x %d mode%s)", __builtin_popcount(presenceBits()),
                1 << __builtin_popcount(modeBits()), modeBits() ? "s" : "");
  r += line("key space", std::to_string(keySpaceSize()), note);
  r += line("valid and canonical", std::to_string(canonicalKeySpaceSize()));
  r += line("requested", std::to_string(k.given), sources);
  r += line("distinct canonical keys", std::to_string(k.before_merge ? k.before_merge : k.keys.size()));
  if (k.before_merge) r += line("after --max-keys", std::to_string(k.keys.size()), "rare keys merged into supersets: key_map.json");
  std::string isas;
  for (KernelIsa i : s.isas) isas += (isas.empty() ? "" : ", ") + std::string(isaName(i));
  r += line("blobs (keys x ISAs)", std::to_string(k.keys.size() * s.isas.size()), isas);
  r += line("up to date", std::to_string(up_to_date));
  r += line("cache hits", std::to_string(cached));
  std::snprintf(note, sizeof note, "(%.1f CPU s in compile+link+verify)", cpu);
  r += line("compiled", std::to_string(compiled), compiled ? note : "");
  r += line("failed", std::to_string(s.failed.size()));
  for (const std::string& f : s.failed) r += "      " + f + "\n";
  r += "code size per blob (bytes, min / median / max):\n";
  for (KernelIsa isa : s.isas) {
    std::vector<uint32_t> sizes;
    for (const BlobRecord& b : s.built)
      if (b.isa == isa) sizes.push_back(b.code_size);
    std::snprintf(note, sizeof note, "(%zu blobs)", sizes.size());
    r += line(isaName(isa), minMedMax(sizes, "%.0f / %.0f / %.0f"), sizes.empty() ? "" : note);
  }
  r += "compile time per blob (s, min / median / max):\n";
  r += line("compiled this run", minMedMax(compile_times, "%.2f / %.2f / %.2f"));
  std::snprintf(note, sizeof note, "(profile %.2f s, %s %.2f s, -j %d)", s.profile_seconds, s.compile_path.c_str(),
                s.ninja_seconds, s.jobs);
  char wall[32];
  std::snprintf(wall, sizeof wall, "%.2f s", s.wall_seconds);
  r += line("total wall time", wall, note);
  return r;
}

}  // namespace tileshade::build
