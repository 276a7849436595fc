// build_tools/build_command.cpp — `build`: options, key selection, ninja, catalog, report.
#include "build_tools/build_command.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <iostream>
#include <map>
#include <optional>
#include <thread>

#include "build_tools/build_outputs.h"
#include "build_tools/build_report.h"
#include "build_tools/catalog_writer.h"
#include "build_tools/key_selection.h"
#include "build_tools/key_set_merge.h"
#include "build_tools/local_build.h"
#include "build_tools/ninja_runner.h"
#include "build_tools/ninja_writer.h"
#include "build_tools/process.h"
#include "build_tools/profile_keys.h"
#include "command_line/arguments.h"
#include "permutations/blob_format.h"
#include "permutations/trusted_files.h"
#include "scene/atomic_file.h"

namespace tileshade::build {

namespace fs = std::filesystem;

namespace {

command_line::CommandSpec buildSpec(const std::string& program) {
  return {"build",
          program + " build [--keys FILE] [--profile SCENE...] [--all [--max N]] [--max-keys N] [options]",
          "Builds permutation blobs of the master shader: every selected key (canonicalised and\n"
          "de-duplicated; the übershader keys are always included) for every ISA, through the content\n"
          "cache and the --compile-path (auto, the default: clang's libraries in process when that\n"
          "module is installed; ninja with the driver). Writes <out>/<key>.<isa>.{bin,h,o}, <out>/catalog.json, and a report on stderr.",
          {{"keys", "FILE", "keys, one per line (A|B|C feature names, numbers or ids; # comments)"},
           {"profile", "SCENE...", "keys the classifier produces for scenes: 'default' or a directory "
                                   "with gbuffer.exr + lights.json",
            0, true},
           {"all", "", "every canonical key (refused above " + std::to_string(kDefaultMaxAllKeys) + " keys)"},
           {"max", "N", "raise the --all limit to N keys"},
           {"max-keys", "N", "at most N keys per specular mode besides the übershader (1.." +
                                 std::to_string(kMaxMergedKeys) + "): the rarest requested keys are merged into "
                                 "the cheapest supersets (features.def weights x uses); <out>/key_map.json says "
                                 "which key serves each requested one"},
           {"spec", "MODE", "specular modes to profile/enumerate/include: exact, sg or both (default)"},
           {"isa", "LIST", "comma-separated ISAs: " + isaNameList() + " (default: all)"},
           {"out", "DIR", "output directory (default: build/permutations when ./build is a directory, else ./permutations-out)"},
           {"jobs", "N", "parallel compiles (default: all cores)", 'j'},
           {"launcher", "CMD", "compiler launcher, e.g. ccache or distcc (DISTCC_HOSTS); implies --compile-path driver"},
           {"compile-path", "PATH", "auto (default: inprocess when its module is installed), inprocess (clang's and "
                                    "lld's libraries on -j threads in this process; a compiler crash is recovered, fails its "
                                    "blob and moves the rest to servers), server (the same libraries in one child "
                                    "process per thread: a compiler crash fails only its blob) or driver (ninja, "
                                    "clang-19 and ld.lld-19 processes per blob)"},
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

/// What the options ask for, checked: everything the build needs before it selects keys.
struct BuildOptions {
  std::vector<PermutationKey> modes;
  std::vector<KernelIsa> isas;
  long long jobs = 0, max_all = 0, max_size = 0, max_keys = 0;  ///< max_keys 0: no merging
  std::string source, include, out, cache;
  CompilePath compile_path = CompilePath::Auto;
};

bool readOptions(const command_line::Arguments& args, BuildOptions* o, std::string* err) {
  if (!parseSpecModes(args.get("spec", "both"), &o->modes, err) || !parseIsas(args.get("isa", allIsaNames()), &o->isas, err))
    return false;
  const long long cores = std::max(1u, std::thread::hardware_concurrency());
  if (!args.getInt("jobs", 1, 4096, cores, &o->jobs, err) ||
      !args.getInt("max", 1, 1LL << 32, kDefaultMaxAllKeys, &o->max_all, err) ||
      !args.getInt("max-size", 1, 1LL << 32, 0, &o->max_size, err) ||
      !args.getInt("max-keys", 1, kMaxMergedKeys, 0, &o->max_keys, err))
    return false;
  if (args.has("max-keys") && args.has("all"))
    return *err = "--max-keys merges the keys of --keys and --profile by how often they are used; --all has no "
                  "uses to merge by",
           false;
  if (!parseCompilePath(args.get("compile-path", "auto"), &o->compile_path))
    return *err = "unknown --compile-path '" + args.get("compile-path") + "' (auto, inprocess, server or driver)", false;
  if (args.has("launcher") && (o->compile_path == CompilePath::InProcess || o->compile_path == CompilePath::Server))
    return *err = "--launcher runs a compiler command line: it needs --compile-path driver (or auto)", false;
  if (args.has("launcher")) o->compile_path = CompilePath::Driver;
  const std::string root = TILESHADE_SOURCE_DIR;
  o->source = absolute(args.get("source", root + "/master_shader/master_shader.c"));
  o->include = absolute(args.get("include", root));
  std::error_code ec;
  if (!fs::is_regular_file(o->source, ec)) return *err = "master shader source " + o->source + " does not exist", false;
  if (!fs::is_directory(o->include, ec)) return *err = "include directory " + o->include + " does not exist", false;
  o->out = args.get("out");
  if (o->out.empty()) o->out = fs::is_directory("build", ec) ? "build/permutations" : "permutations-out";
  o->out = absolute(o->out);
  o->cache = args.has("no-cache") ? "" : absolute(args.get("cache", o->out + "/.cache"));
  return true;
}

/// The keys a mode's merge starts from: a key whose specular code runs belongs to its own mode, a
/// key without specular code to every mode (to the mode it was profiled in, when it was).
void addUses(const std::vector<PermutationKey>& modes, std::optional<PermutationKey> profiled_in, PermutationKey key,
             uint64_t uses, std::vector<std::vector<KeyUse>>* per_mode, std::vector<PermutationKey>* unmerged) {
  const PermutationKey k = canonicalize(key);
  bool placed = false;
  for (size_t m = 0; m < modes.size(); ++m) {
    if (!canServe(uberKey(modes[m]), k) || (profiled_in && *profiled_in != modes[m])) continue;
    (*per_mode)[m].push_back({k, uses});
    placed = true;
  }
  if (!placed) unmerged->push_back(k);  // of a mode --spec does not build: kept as given
}

/// Keys from --keys, --all and --profile, plus the übershaders; merged to --max-keys per mode.
/// *profile_seconds: the profiling; *merged: the merged sets (empty without --max-keys).
bool selectKeys(const command_line::Arguments& args, const BuildOptions& o, const SceneKeyCounter& count_keys,
                KeySelection* sel, double* profile_seconds, std::vector<MergedKeySet>* merged, std::string* err) {
  std::vector<std::vector<KeyUse>> per_mode(o.modes.size());
  std::vector<PermutationKey> unmerged;
  for (const std::string& file : args.all("keys")) {
    std::vector<PermutationKey> keys;
    std::vector<uint64_t> uses;
    if (!readKeysFile(file, &keys, err, &uses)) return false;
    sel->from_file += keys.size();
    addKeys(sel, keys);
    for (size_t i = 0; i < keys.size(); ++i) addUses(o.modes, std::nullopt, keys[i], uses[i], &per_mode, &unmerged);
  }
  if (args.has("all")) {
    const std::vector<PermutationKey> all = allCanonicalKeys(o.modes);
    if (all.size() > size_t(o.max_all))
      return *err = "--all would build " + std::to_string(all.size()) + " canonical keys (x " +
                    std::to_string(o.isas.size()) + " ISAs = " + std::to_string(all.size() * o.isas.size()) +
                    " blobs), above the limit of " + std::to_string(o.max_all) +
                    " keys; narrow it with --spec or raise the limit with --max N",
             false;
    sel->from_all = all.size();
    addKeys(sel, all);
  }
  const auto tp = std::chrono::steady_clock::now();
  for (const std::string& scene : args.all("profile")) {
    std::vector<ProfiledKey> keys;
    if (!profileSceneKeys(scene, o.modes, o.cache, count_keys, &keys, err)) return false;
    std::vector<PermutationKey> plain;  // each key once, whichever modes used it
    for (const ProfiledKey& p : keys) {
      if (std::find(plain.begin(), plain.end(), p.key) == plain.end()) plain.push_back(p.key);
      addUses(o.modes, p.mode, p.key, p.subtiles, &per_mode, &unmerged);
    }
    sel->from_profile += plain.size();
    addKeys(sel, plain);
  }
  *profile_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - tp).count();
  if (o.max_keys > 0) {
    KeySelection unmerged_selection = *sel;
    finishSelection(&unmerged_selection, o.modes);
    sel->before_merge = unmerged_selection.keys.size();
    sel->keys = unmerged;
    for (size_t m = 0; m < o.modes.size(); ++m) {
      merged->push_back(mergeKeySet(per_mode[m], size_t(o.max_keys), o.modes[m]));
      sel->keys.insert(sel->keys.end(), merged->back().keys.begin(), merged->back().keys.end());
    }
  }
  finishSelection(sel, o.modes);
  return true;
}

/// The output and cache directories exist and may be used; a --sign key is readable.
bool prepareDirectories(const command_line::Arguments& args, const BuildOptions& o, std::string* err) {
  std::error_code ec;
  fs::create_directories(o.out, ec);
  if (ec || access(o.out.c_str(), W_OK) != 0) return *err = "cannot write to output directory " + o.out, false;
  if (!o.cache.empty()) {
    fs::create_directories(o.cache, ec);
    if (ec) return *err = "cannot create cache directory " + o.cache + ": " + ec.message(), false;
    if (!args.has("trust-cache") && !checkTrustedDirectory(o.cache, {"content cache", "--trust-cache"}, err))
      return false;
  }
  std::string key_text;
  return !args.has("sign") ||
         readTrustedFile(args.get("sign"), 4096, true, true, {"secret key", nullptr}, &key_text, err);
}

/// What building the blobs gave: ninja's or the local pool's outcome in one shape.
struct BlobsRun {
  bool ok = false;
  std::vector<std::string> failed;  ///< stems
  std::string error;                ///< the runner itself failed
  bool fatal = false;               ///< ... before building anything
  double seconds = 0;
  bool catalog_written = false;     ///< ninja's catalog edge wrote it
};

NinjaPlan planOf(const command_line::Arguments& args, const BuildOptions& o, const KeySelection& sel,
                 const std::string& catalog_name) {
  NinjaPlan plan;
  plan.tool = selfExecutable();
  plan.source = o.source;
  plan.include_dir = o.include;
  plan.out_dir = o.out;
  plan.cache_dir = o.cache;
  plan.launcher = args.get("launcher");
  plan.trust_cache = args.has("trust-cache");
  plan.catalog_name = catalog_name;
  plan.max_size = (unsigned long long)o.max_size;
  plan.keys = sel.keys;
  plan.isas = o.isas;
  return plan;
}

BlobsRun buildWithNinja(const NinjaPlan& plan, int jobs) {
  BlobsRun b;
  const std::string ninja = findNinja();
  b.fatal = true;
  if (ninja.empty()) return b.error = "cannot find ninja on PATH (install ninja-build)", b;
  if (!writeNinjaFile(plan, &b.error)) return b;
  const NinjaRun run = runNinja(ninja, plan.out_dir, jobs, isatty(2), std::cerr);
  if (run.exit_code < 0) return b.error = run.error, b;
  b.fatal = false;
  for (const std::string& f : run.failed)
    b.failed.push_back(f.size() > 4 && f.ends_with(".bin") ? f.substr(0, f.size() - 4) : f);
  b.ok = run.exit_code == 0 && b.failed.empty();
  if (!b.ok && b.failed.empty()) b.error = "ninja failed: " + run.error;
  b.seconds = run.seconds;
  b.catalog_written = b.ok;
  return b;
}

BlobsRun buildInProcess(const command_line::Arguments& args, const BuildOptions& o, const KeySelection& sel) {
  std::vector<BlobCompileRequest> requests;
  for (PermutationKey k : sel.keys)
    for (KernelIsa isa : o.isas) {
      BlobCompileRequest req;
      req.key = k;
      req.isa = isa;
      req.source = o.source;
      req.include_dir = o.include;
      req.out_dir = o.out;
      req.cache_dir = o.cache;
      req.trust_cache = args.has("trust-cache");
      req.max_image_size = uint64_t(o.max_size);
      req.compile_path = o.compile_path == CompilePath::Server ? CompilePath::Server : CompilePath::InProcess;
      requests.push_back(req);
    }
  const LocalBuildRun run = runLocalBuild(requests, o.cache, int(o.jobs), isatty(2), std::cerr);
  BlobsRun b;
  b.failed = run.failed;
  b.ok = run.failed.empty();
  b.seconds = run.seconds;
  return b;
}

}  // namespace

int runBuildCommand(const std::vector<std::string>& argv, const std::string& program,
                    const SceneKeyCounter& count_keys) {
  const auto t0 = std::chrono::steady_clock::now();
  const command_line::CommandSpec cmd = buildSpec(program);
  command_line::Arguments args;
  std::string err;
  auto fail = [&](const std::string& m) {
    std::cerr << program << " build: " << m << "\n";
    return 1;
  };
  if (int rc = command_line::handleParse(cmd, args, argv); rc >= 0) return rc;
  BuildOptions o;
  KeySelection sel;
  double profile_seconds = 0;
  std::vector<MergedKeySet> merged;
  // Bad options, keys or scenes fail before the output directory is created.
  if (!readOptions(args, &o, &err) || !selectKeys(args, o, count_keys, &sel, &profile_seconds, &merged, &err))
    return fail(err);
  const std::string catalog_name = args.get("name", "permutations");
  // Both paths refuse what build.ninja could not hold (a control character in a path): the
  // in-process path writes the same depfiles.
  const NinjaPlan plan = planOf(args, o, sel, catalog_name);
  if (const std::string problem = ninjaPlanProblem(plan); !problem.empty()) return fail(problem);
  if (!prepareDirectories(args, o, &err)) return fail(err);
  Toolchain tc;
  if (!findToolchain(&tc, &err)) return fail(err);
  // auto: in process when the module is there (a launcher needs a command line: driver).
  const bool in_process = o.compile_path == CompilePath::InProcess || o.compile_path == CompilePath::Server ||
                          (o.compile_path == CompilePath::Auto && !inprocessModulePath().empty());
  std::vector<std::string> stems;
  std::map<std::string, fs::file_time_type> before;
  std::error_code ec;
  for (PermutationKey k : sel.keys)
    for (KernelIsa isa : o.isas) {
      stems.push_back(blobStem(k, isa));
      const auto t = fs::last_write_time(o.out + "/" + stems.back() + ".json", ec);
      if (!ec) before[stems.back()] = t;
    }
  std::cerr << program << " build: " << sel.keys.size() << " keys x " << o.isas.size() << " ISAs = " << stems.size()
            << " blobs -> " << o.out << " (" << (in_process ? "in process" : "ninja + driver") << ")\n";
  const BlobsRun run = in_process ? buildInProcess(args, o, sel) : buildWithNinja(plan, int(o.jobs));
  if (run.fatal) return fail(run.error);

  // ---- catalog, extra outputs, report --------------------------------------------------------
  BuildSummary summary;
  summary.selection = sel;
  summary.isas = o.isas;
  summary.jobs = int(o.jobs);
  summary.profile_seconds = profile_seconds;
  summary.ninja_seconds = run.seconds;
  summary.compile_path = in_process ? "in process" : "ninja";
  if (!readRecords(o.out, stems, &summary.built, &err)) return fail(err);
  for (const BlobRecord& r : summary.built) {
    const auto it = before.find(r.stem);
    const auto t = fs::last_write_time(o.out + "/" + r.stem + ".json", ec);
    summary.ran.push_back(it == before.end() || ec || t != it->second);
  }
  summary.failed = run.failed;
  const bool ok = run.ok;
  if ((!ok || !run.catalog_written) && !writeCatalog(o.out, catalog_name, summary.built, &err)) return fail(err);
  if (args.has("compile-commands") || args.has("compile-commands-key")) {
    CompileCommandsInput cc{tc, o.source, o.include, o.out, sel.keys, o.isas};
    if (args.has("compile-commands-key")) {
      const auto k = parseKey(args.get("compile-commands-key"), &err);
      if (!k) return fail(err);
      cc.keys = {canonicalize(*k)};
    }
    if (!writeCompileCommands(cc, &err)) return fail(err);
  }
  if (ok && (args.has("embed-cpp") || args.has("archive")) &&
      !writeEmbedding(o.out, summary.built, args.get("embed-cpp"), args.get("archive"), &err))
    return fail(err);
  // key_map.json: which built key serves each requested one (a build without --max-keys removes
  // an earlier build's map, which would not describe this catalog).
  if (!merged.empty()) {
    if (!writeBytesAtomically(o.out + "/key_map.json", keyMapJson(merged, size_t(o.max_keys)), &err)) return fail(err);
    for (const MergedKeySet& m : merged)
      std::cerr << program << " build: --max-keys " << o.max_keys << ", " << (m.mode.has(Feature::SpecSg) ? "sg" : "exact")
                << ": " << m.map.size() << " requested keys -> " << m.keys.size()
                << " built besides the übershader (" << o.out << "/key_map.json)\n";
  } else {
    fs::remove(o.out + "/key_map.json", ec);
  }
  if (ok && args.has("sign")) {
    if (!signCatalog(o.out, args.get("sign"), &err)) return fail(err);
  } else {
    removeCatalogSignature(o.out);
  }
  summary.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::cerr << formatReport(summary);
  if (!ok) {
    if (!run.error.empty() && summary.failed.empty())
      std::cerr << program << " build: " << run.error << "\n";
    else
      std::cerr << program << " build: " << summary.failed.size() << " of " << stems.size() << " blobs failed\n";
    return 1;
  }
  return 0;
}

}  // namespace tileshade::build
