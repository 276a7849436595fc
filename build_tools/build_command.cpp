// build_tools/build_command.cpp — `build`: options, key selection, ninja, catalog, report.
#include "build_tools/build_command.h"

#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <iostream>
#include <map>
#include <thread>

#include "build_tools/build_outputs.h"
#include "build_tools/build_report.h"
#include "build_tools/catalog_writer.h"
#include "build_tools/key_selection.h"
#include "build_tools/ninja_runner.h"
#include "build_tools/ninja_writer.h"
#include "build_tools/process.h"
#include "build_tools/profile_keys.h"
#include "command_line/arguments.h"
#include "permutations/blob_format.h"
#include "permutations/trusted_files.h"

namespace tileshade::build {

namespace fs = std::filesystem;

namespace {

command_line::CommandSpec buildSpec(const std::string& program) {
  return {"build",
          program + " build [--keys FILE] [--profile SCENE...] [--all [--max N]] [options]",
          "Builds permutation blobs of the master shader: every selected key (canonicalised and\n"
          "de-duplicated; the übershader keys are always included) for every ISA, through ninja and\n"
          "the content cache. Writes <out>/<key>.<isa>.{bin,h,o}, <out>/catalog.json and a report.",
          {{"keys", "FILE", "keys, one per line (A|B|C feature names, numbers or ids; # comments)"},
           {"profile", "SCENE...", "keys the classifier produces for scenes: 'default' or a directory "
                                   "with gbuffer.exr + lights.json",
            0, true},
           {"all", "", "every canonical key (refused above " + std::to_string(kDefaultMaxAllKeys) + " keys)"},
           {"max", "N", "raise the --all limit to N keys"},
           {"spec", "MODE", "specular modes to profile/enumerate/include: exact, sg or both (default)"},
           {"isa", "LIST", "comma-separated ISAs: " + isaNameList() + " (default: all)"},
           {"out", "DIR", "output directory (default build/permutations, or ./permutations-out)"},
           {"jobs", "N", "parallel compiles (default: all cores)", 'j'},
           {"launcher", "CMD", "compiler launcher, e.g. ccache or distcc (DISTCC_HOSTS)"},
           {"cache", "DIR", "content cache (default <out>/.cache)"},
           {"no-cache", "", "do not use the content cache"},
           {"trust-cache", "", "accept a cache directory or entries that group or others can write"},
           {"sign", "KEY", "sign catalog.json with this secret key (from `tileshade keygen`): writes catalog.sig"},
           {"source", "FILE", "master shader source (default <project>/master_shader/master_shader.c)"},
           {"include", "DIR", "include directory (default: the project root)"},
           {"name", "NAME", "catalog name (default permutations)"},
           {"compile-commands", "", "write <out>/compile_commands.json (one entry per built key and ISA)"},
           {"compile-commands-key", "K", "... for this key only"},
           {"max-size", "BYTES", "largest blob image (default: the default overlay area)"},
           {"embed-cpp", "FILE", "write the embeddedBlobs() table of the built blobs (CMake embedding)"},
           {"archive", "FILE", "write a static archive of the built .o blobs (CMake embedding)"}},
          0, 0, program};
}

std::string absolute(const std::string& p) {
  std::error_code ec;
  const fs::path a = fs::absolute(p, ec);
  return ec ? p : a.lexically_normal().string();
}

/// "avx2,avx512": every ISA of kernel_isas.def, the default --isa list.
std::string allIsaNames() {
  std::string s;
  for (KernelIsa isa : kernelIsasByPreference()) s = std::string(isaName(isa)) + (s.empty() ? "" : ",") + s;
  return s;
}

bool parseIsas(const std::string& list, std::vector<KernelIsa>* out, std::string* err) {
  size_t start = 0;
  while (start <= list.size()) {
    size_t end = list.find(',', start);
    if (end == std::string::npos) end = list.size();
    const std::string name = list.substr(start, end - start);
    KernelIsa isa;
    if (!parseIsa(name, &isa)) {
      *err = "unknown ISA '" + name + "' in --isa (" + isaNameList() + ")";
      return false;
    }
    if (std::find(out->begin(), out->end(), isa) == out->end()) out->push_back(isa);
    start = end + 1;
  }
  return true;
}

}  // namespace

int runBuildCommand(const std::vector<std::string>& argv, const std::string& program) {
  const auto t0 = std::chrono::steady_clock::now();
  auto since = [](auto t) { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count(); };
  const command_line::CommandSpec cmd = buildSpec(program);
  command_line::Arguments args;
  std::string err;
  auto fail = [&](const std::string& m) {
    std::cerr << program << " build: " << m << "\n";
    return 1;
  };
  if (int rc = command_line::handleParse(cmd, args, argv); rc >= 0) return rc;
  std::vector<PermutationKey> modes;
  std::vector<KernelIsa> isas;
  if (!parseSpecModes(args.get("spec", "both"), &modes, &err) || !parseIsas(args.get("isa", allIsaNames()), &isas, &err))
    return fail(err);
  long long jobs = 0, max_all = 0, max_size = 0;
  const long long cores = std::max(1u, std::thread::hardware_concurrency());
  if (!args.getInt("jobs", 1, 4096, cores, &jobs, &err) ||
      !args.getInt("max", 1, 1LL << 32, kDefaultMaxAllKeys, &max_all, &err) ||
      !args.getInt("max-size", 1, 1LL << 32, 0, &max_size, &err))
    return fail(err);
  const std::string root = TILESHADE_SOURCE_DIR;
  const std::string source = absolute(args.get("source", root + "/master_shader/master_shader.c"));
  const std::string include = absolute(args.get("include", root));
  std::error_code ec;
  if (!fs::is_regular_file(source, ec)) return fail("master shader source " + source + " does not exist");
  if (!fs::is_directory(include, ec)) return fail("include directory " + include + " does not exist");

  // ---- keys --------------------------------------------------------------------------------
  KeySelection sel;
  for (const std::string& file : args.all("keys")) {
    std::vector<PermutationKey> keys;
    if (!readKeysFile(file, &keys, &err)) return fail(err);
    sel.from_file += keys.size();
    addKeys(&sel, keys);
  }
  if (args.has("all")) {
    const std::vector<PermutationKey> all = allCanonicalKeys(modes);
    if (all.size() > size_t(max_all))
      return fail("--all would build " + std::to_string(all.size()) + " canonical keys (x " +
                  std::to_string(isas.size()) + " ISAs = " + std::to_string(all.size() * isas.size()) +
                  " blobs), above the limit of " + std::to_string(max_all) +
                  " keys; narrow it with --spec or raise the limit with --max N");
    sel.from_all = all.size();
    addKeys(&sel, all);
  }
  std::string out = args.get("out");
  if (out.empty()) out = fs::is_directory("build", ec) ? "build/permutations" : "permutations-out";
  out = absolute(out);
  const std::string cache = args.has("no-cache") ? "" : absolute(args.get("cache", out + "/.cache"));
  const auto tp = std::chrono::steady_clock::now();
  for (const std::string& scene : args.all("profile")) {
    std::vector<PermutationKey> keys;
    if (!profileSceneKeys(scene, modes, cache, &keys, &err)) return fail(err);
    sel.from_profile += keys.size();
    addKeys(&sel, keys);
  }
  const double profile_seconds = since(tp);
  finishSelection(&sel, modes);
  // Created only now: bad keys or scenes leave nothing behind.
  fs::create_directories(out, ec);
  if (ec || access(out.c_str(), W_OK) != 0) return fail("cannot write to output directory " + out);
  if (!cache.empty()) {
    fs::create_directories(cache, ec);
    if (ec) return fail("cannot create cache directory " + cache + ": " + ec.message());
    if (!args.has("trust-cache") && !checkTrustedDirectory(cache, {"content cache", "--trust-cache"}, &err))
      return fail(err);
  }
  if (args.has("sign")) {  // a bad key fails now, before any compile
    std::string key_text;
    if (!readTrustedFile(args.get("sign"), 4096, true, true, {"secret key", nullptr}, &key_text, &err))
      return fail(err);
  }

  Toolchain tc;
  if (!findToolchain(&tc, &err)) return fail(err);
  const std::string ninja = findNinja();
  if (ninja.empty()) return fail("cannot find ninja on PATH (install ninja-build)");

  // ---- ninja -------------------------------------------------------------------------------
  NinjaPlan plan;
  plan.tool = selfExecutable();
  plan.source = source;
  plan.include_dir = include;
  plan.out_dir = out;
  plan.cache_dir = cache;
  plan.launcher = args.get("launcher");
  plan.trust_cache = args.has("trust-cache");
  plan.catalog_name = args.get("name", "permutations");
  plan.max_size = (unsigned long long)max_size;
  plan.keys = sel.keys;
  plan.isas = isas;
  if (!writeNinjaFile(plan, &err)) return fail(err);
  std::vector<std::string> stems;
  std::map<std::string, fs::file_time_type> before;
  for (PermutationKey k : sel.keys)
    for (KernelIsa isa : isas) {
      stems.push_back(blobStem(k, isa));
      const auto t = fs::last_write_time(out + "/" + stems.back() + ".json", ec);
      if (!ec) before[stems.back()] = t;
    }
  std::cerr << program << " build: " << sel.keys.size() << " keys x " << isas.size() << " ISAs = " << stems.size()
            << " blobs -> " << out << "\n";
  const NinjaRun run = runNinja(ninja, out, int(jobs), isatty(2), std::cerr);
  if (run.exit_code < 0) return fail(run.error);

  // ---- catalog, extra outputs, report --------------------------------------------------------
  BuildSummary summary;
  summary.selection = sel;
  summary.isas = isas;
  summary.jobs = int(jobs);
  summary.profile_seconds = profile_seconds;
  summary.ninja_seconds = run.seconds;
  if (!readRecords(out, stems, &summary.built, &err)) return fail(err);
  for (const BlobRecord& r : summary.built) {
    const auto it = before.find(r.stem);
    const auto t = fs::last_write_time(out + "/" + r.stem + ".json", ec);
    summary.ran.push_back(it == before.end() || ec || t != it->second);
  }
  for (const std::string& f : run.failed) {
    const std::string stem = f.size() > 4 && f.ends_with(".bin") ? f.substr(0, f.size() - 4) : f;
    summary.failed.push_back(stem);
  }
  const bool ok = run.exit_code == 0 && summary.failed.empty();
  if (!ok && !writeCatalog(out, plan.catalog_name, summary.built, &err)) return fail(err);
  if (args.has("compile-commands") || args.has("compile-commands-key")) {
    CompileCommandsInput cc{tc, source, include, out, sel.keys, isas};
    if (args.has("compile-commands-key")) {
      const auto k = parseKey(args.get("compile-commands-key"), &err);
      if (!k) return fail(err);
      cc.keys = {canonicalize(*k)};
    }
    if (!writeCompileCommands(cc, &err)) return fail(err);
  }
  if (ok && (args.has("embed-cpp") || args.has("archive")) &&
      !writeEmbedding(out, summary.built, args.get("embed-cpp"), args.get("archive"), &err))
    return fail(err);
  if (ok && args.has("sign")) {
    if (!signCatalog(out, args.get("sign"), &err)) return fail(err);
  } else {
    removeCatalogSignature(out);
  }
  summary.wall_seconds = since(t0);
  std::cerr << formatReport(summary);
  if (!ok) {
    if (!run.error.empty() && summary.failed.empty())
      std::cerr << program << " build: ninja failed: " << run.error << "\n";
    else
      std::cerr << program << " build: " << summary.failed.size() << " of " << stems.size() << " blobs failed\n";
    return 1;
  }
  return 0;
}

}  // namespace tileshade::build
