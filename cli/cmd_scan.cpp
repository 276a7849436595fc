// cli/cmd_scan.cpp — `tileshade scan`: checks the master shader's PERM_* macros against the feature table.
#include <chrono>
#include <filesystem>
#include <functional>
#include <iomanip>
#include <iostream>
#include <map>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "build_tools/source_scanner.h"
#include "cli/commands.h"
#include "permutations/permutation_key.h"

namespace tileshade::cli {
namespace {

namespace fs = std::filesystem;

/// The project root of a master shader: X for X/master_shader/<file>, else the file's folder.
std::string projectRootOf(const std::string& source) {
  const fs::path p = fs::absolute(source).lexically_normal();
  if (p.parent_path().filename() == "master_shader") return p.parent_path().parent_path().string();
  return p.parent_path().string();
}

/// Every value of a repeatable option ("--name V" or "--name=V"); the parser keeps only the last.
std::vector<std::string> allValues(const Argv& argv, const std::string& name) {
  std::vector<std::string> values;
  for (size_t i = 0; i < argv.size(); ++i) {
    if (argv[i] == "--" + name && i + 1 < argv.size())
      values.push_back(argv[++i]);
    else if (argv[i].rfind("--" + name + "=", 0) == 0)
      values.push_back(argv[i].substr(name.size() + 3));
  }
  return values;
}

struct Printer {
  std::string root;
  std::string rel(const std::string& path) const {
    const std::string prefix = root + "/";
    return path.rfind(prefix, 0) == 0 ? path.substr(prefix.size()) : path;
  }
  std::string at(const MacroUse& u) const {
    return rel(u.file) + ":" + std::to_string(u.line) + ":" + std::to_string(u.column);
  }
};

nlohmann::ordered_json useJson(const MacroUse& u) {
  nlohmann::ordered_json j{{"macro", u.macro},   {"file", u.file},           {"line", u.line},
                   {"column", u.column}, {"in_condition", u.in_condition}, {"active", u.active}};
  if (!u.suggestion.empty()) j["suggestion"] = u.suggestion;
  return j;
}

nlohmann::ordered_json resultJson(const ScanResult& r, const std::string& source, double ms) {
  auto uses = [](const std::vector<MacroUse>& v) {
    nlohmann::ordered_json a = nlohmann::ordered_json::array();
    for (const MacroUse& u : v) a.push_back(useJson(u));
    return a;
  };
  nlohmann::ordered_json edges = nlohmann::ordered_json::array();
  for (const auto& [from, to] : r.include_edges) edges.push_back({{"from", from}, {"to", to}});
  return nlohmann::ordered_json{{"source", source},
                        {"clean", r.clean()},
                        {"elapsed_ms", ms},
                        {"uses", uses(r.uses)},
                        {"includes", r.includes},
                        {"system_includes", r.system_includes},
                        {"include_edges", edges},
                        {"undeclared", uses(r.undeclared)},
                        {"definitions", uses(r.definitions)},
                        {"defined_tests", uses(r.defined_tests)},
                        {"unused_features", r.unused_features},
                        {"diagnostics", r.diagnostics}};
}

void printGraph(const ScanResult& r, const std::string& source, const Printer& p) {
  std::map<std::string, std::vector<std::string>> children;
  for (const auto& [from, to] : r.include_edges) children[from].push_back(to);
  std::set<std::string> shown;
  std::function<void(const std::string&, int)> walk = [&](const std::string& f, int depth) {
    const bool again = !shown.insert(f).second;
    std::cout << std::string(2 + 2 * depth, ' ') << p.rel(f) << (again && children.count(f) ? " (above)" : "")
              << "\n";
    if (again) return;
    for (const std::string& c : children[f]) walk(c, depth + 1);
  };
  std::cout << "include graph (files a build and a file watcher must track):\n";
  walk(source, 0);
  for (const std::string& f : r.system_includes) std::cout << "  (system) " << f << "\n";
}

}  // namespace

int runScan(const Argv& argv) {
  const CommandSpec spec{
      "scan",
      "tileshade scan [--source PATH] [--include DIR]... [--json] [--graph]",
      "Parses the master shader with libclang (the kernel flags, every PERM_* defined to 1) and\n"
      "token-walks every file of its include graph, active and inactive branches alike, for\n"
      "identifiers starting with PERM_ in #if conditions and in code. Errors: a PERM_* that is\n"
      "not in the feature table (permutations/features.def), a #define/#undef of a PERM_* in the\n"
      "shader, a clang error. Warnings: a table feature never tested, an #ifdef/defined() of a\n"
      "feature (always true). Exit status 1 on any error, else 0.",
      {{"source", "PATH",
        "shader to scan (default: master_shader/master_shader.c); X/master_shader/F includes from X"},
       {"include", "DIR", "another include directory (repeatable)"},
       {"json", "", "print the whole scan result as JSON"},
       {"graph", "", "print the include graph"}},
      0,
      0};
  Arguments args;
  if (int rc = handleParse(spec, args, argv); rc >= 0) return rc;
  const std::string source = fs::absolute(
      args.get("source", std::string(TILESHADE_SOURCE_DIR) + "/master_shader/master_shader.c"))
                                 .lexically_normal()
                                 .string();
  const Printer p{projectRootOf(source)};
  std::vector<std::string> include_dirs{p.root};
  for (const std::string& dir : allValues(argv, "include")) include_dirs.push_back(dir);

  ScanResult r;
  std::string err;
  const auto t0 = std::chrono::steady_clock::now();
  if (!scanMasterShader(source, include_dirs, {}, &r, &err)) return fail("scan", err);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();

  // Errors and warnings go to stderr, compiler style; the report to stdout.
  for (const MacroUse& u : r.undeclared)
    std::cerr << p.at(u) << ": error: " << u.macro
              << " is not in the feature table (permutations/features.def)"
              << (u.suggestion.empty() ? "" : "; did you mean " + u.suggestion + "?")
              << (u.active ? "" : " [in an inactive branch]") << "\n";
  for (const MacroUse& u : r.definitions)
    std::cerr << p.at(u) << ": error: " << u.macro
              << " is defined in the shader; feature macros come from the command line only\n";
  for (const std::string& d : r.diagnostics) std::cerr << p.rel(d) << " [clang]\n";
  for (const MacroUse& u : r.defined_tests)
    std::cerr << p.at(u) << ": warning: " << u.macro
              << " is tested for definition, which is always true (features are 0 or 1); use #if\n";
  for (const std::string& m : r.unused_features) {
    const FeatureInfo* f = findFeatureByMacro(m);
    std::cerr << "warning: " << m << " (" << (f ? f->name : "?")
              << ") is in the feature table but the master shader never tests it\n";
  }

  const size_t errors = r.undeclared.size() + r.definitions.size() + r.diagnostics.size();
  const size_t warnings = r.unused_features.size() + r.defined_tests.size();
  if (args.has("json")) {
    std::cout << resultJson(r, source, ms).dump(2) << "\n";
    return errors ? 1 : 0;
  }
  struct Count {
    int cond = 0, code = 0, inactive = 0;
  };
  std::map<std::string, Count> counts;
  for (const MacroUse& u : r.uses) {
    Count& c = counts[u.macro];
    (u.in_condition ? c.cond : c.code)++;
    c.inactive += !u.active;
  }
  std::cout << "scan " << p.rel(source) << " (root " << p.root << ")\n"
            << "macros used (#if conditions / code / of those, in inactive branches):\n";
  for (const auto& [macro, c] : counts) {
    std::cout << "  " << std::left << std::setw(26) << macro << std::right << std::setw(3)
              << c.cond + c.code << "   (" << c.cond << " #if, " << c.code << " code";
    if (c.inactive) std::cout << ", " << c.inactive << " inactive";
    std::cout << ")" << (findFeatureByMacro(macro) ? "" : "  NOT IN TABLE") << "\n";
  }
  if (args.has("graph")) printGraph(r, source, p);

  size_t tested = 0, live = 0;
  for (const FeatureInfo& f : featureTable()) {
    live += f.kind != FeatureKind::Retired;
    tested += f.kind != FeatureKind::Retired && counts.count(f.macro);
  }
  std::ostringstream ms_text;
  ms_text << std::fixed << std::setprecision(1) << ms;
  std::cout << (errors ? "FAILED" : "OK") << ": " << tested << " of " << live
            << " table features tested, " << r.uses.size() << " uses in " << r.includes.size() + 1
            << " project files, " << r.undeclared.size() << " undeclared, " << errors << " error(s), "
            << warnings << " warning(s); " << ms_text.str() << " ms\n";
  return errors ? 1 : 0;
}

}  // namespace tileshade::cli
