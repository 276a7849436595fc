// cli/render_settings.cpp — parsing --mode, --spec, --workers, --cull, --disable, --isa, the
// local-store budget flags and the measured approximations (--attenuation-cutoff, --cone-max-nl).
#include "cli/render_settings.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "cli/catalog_loading.h"
#include "command_line/closest_name.h"
#include "overlay_runtime/optimisations.h"
#include "permutations/kernel_isa.h"
#include "permutations/local_store_plan.h"

namespace tileshade::cli {

std::vector<OptionSpec> renderSettingOptions() {
  std::vector<OptionSpec> o = {
      {"mode", "MODE", "perm (default: permutations through the overlay cache), uber (übershader everywhere) or reference"},
      {"strict", "", "perm: fail when a subtile has no exact permutation in the catalog"},
      {"eviction", "POLICY", "perm: overlay eviction policy, lru (default) or flush"},
      {"no-group", "", "perm: do not group a tile's subtiles by key"},
      {"resident-slack", "F", "perm: use a resident superset up to F costlier instead of loading (default 0.25; -1 off)"},
      {"spec", "MODEL", "specular model: exact (pow, default) or sg (spherical Gaussian)"},
      {"workers", "N", "worker threads (default: all cores)"},
      {"cull", "LEVEL", "none | tile | subtile | full (default): culling stages to run"},
      {"disable", "LIST", "optimisations to switch off, to measure them (comma list; all: every one; help: what each does): " + optimisationFlagList()},
      {"isa", "ISA", "kernel ISA: " + isaNameList() + " (default: the best this CPU runs)"},
      {"local-store", "BYTES", "bytes of each worker's local store (default 262144)"},
      {"overlay", "BYTES", "bytes of its overlay (code) area (default: the rest of the local store)"},
      {"tile-lights", "N", "lights one tile pass holds in the local store (default 512)"},
      {"attenuation-cutoff", "F", "approximation: end each light where its attenuation falls to F of its value at R/2 ([0, 1]; default 0 = exact; error-report rows 'cutoff F')"},
      {"cone-max-nl", "F", "approximation: also cull lights with N.L <= F over a whole subtile ([0, 1); default 0 = exact; rows 'cone N.L F')"},
  };
  const std::vector<OptionSpec> catalog = catalogOptions();
  o.insert(o.begin() + 1, catalog.begin(), catalog.end());
  return o;
}

const char* defaultModeName() { return "perm"; }

namespace {

/// A --name word among `names` (index into `values`), or an error listing them.
template <typename T>
bool parseChoice(const Arguments& args, const char* name, const char* fallback,
                 std::initializer_list<std::pair<const char*, T>> choices, T* out, std::string* err) {
  const std::string v = args.get(name, fallback);
  std::string list;
  for (const auto& [word, value] : choices) {
    if (v == word) return *out = value, true;
    list += (list.empty() ? "" : "|") + std::string(word);
  }
  *err = "unknown --" + std::string(name) + " '" + v + "' (" + list + ")";
  return false;
}

bool parseNumber(const Arguments& args, const char* name, double lo, double hi, const char* what, double* out,
                 std::string* err) {
  if (!args.has(name)) return true;
  char* end = nullptr;
  const std::string v = args.get(name);
  const double f = std::strtod(v.c_str(), &end);
  if (v.empty() || *end != '\0' || !(f >= lo && f <= hi)) {
    *err = "option --" + std::string(name) + ": expected " + what + ", got '" + v + "'";
    return false;
  }
  *out = f;
  return true;
}

bool parseDisabled(const Arguments& args, uint32_t* disabled, std::string* err) {
  std::stringstream ss(args.get("disable"));
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (item.empty()) continue;
    if (item == "help") {
      *err = "--disable help stands alone: it lists the optimisations and renders nothing";
      return false;
    }
    if (item == "all") {
      for (const OptimisationInfo& r : optimisations()) *disabled |= r.bit;
      continue;
    }
    const OptimisationInfo* row = findOptimisation(item);
    if (!row) {
      std::vector<std::string> flags;
      for (const OptimisationInfo& r : optimisations()) flags.push_back(r.flag);
      *err = "unknown optimisation '" + item + "' in --disable" + command_line::didYouMean(item, flags) + " (" +
             optimisationFlagList() + ", all; help lists what each does)";
      return false;
    }
    *disabled |= row->bit;
  }
  return true;
}

/// --mode perm's options: catalog, strict, grouping, resident slack, eviction.
bool parsePermSettings(const Arguments& args, RenderSettings* s, std::string* err) {
  api::RendererOptions& o = s->options;
  o.kernels = api::KernelMode::Permutations;
  if (!loadCatalog(args, "render", o.specular, &s->catalog, err)) return false;
  o.strict = args.has("strict");
  o.group_by_key = !args.has("no-group");
  double slack = o.resident_slack;
  if (!parseNumber(args, "resident-slack", -1.0, 100.0, "a number in [-1, 100]", &slack, err)) return false;
  o.resident_slack = float(slack);
  return parseChoice<api::Eviction>(args, "eviction", "lru",
                                    {{"lru", api::Eviction::LeastRecentlyUsed}, {"flush", api::Eviction::FlushAll}},
                                    &o.eviction, err);
}

}  // namespace

bool printDisableHelp(const Arguments& args) {
  if (args.get("disable") != "help") return false;
  std::printf("optimisations --disable switches off (include/tileshade/optimisations.def):\n");
  for (const OptimisationInfo& r : optimisations())
    std::printf("  %-13s %s\n  %-13s without it: %s (%s)\n", r.flag, r.on, "", r.off,
                r.same_bits ? "the same bits" : "other bits, within the shipping error bound");
  return true;
}

bool parseRenderSettings(const Arguments& args, RenderSettings* s, std::string* err) {
  api::RendererOptions& o = s->options;
  s->mode_name = args.get("mode", defaultModeName());
  if (s->mode_name != "reference" && s->mode_name != "uber" && s->mode_name != "perm") {
    *err = "unknown --mode '" + s->mode_name + "' (reference|uber|perm)";
    return false;
  }
  s->reference = s->mode_name == "reference";
  o.kernels = s->reference ? api::KernelMode::Reference : api::KernelMode::Ubershader;
  if (!parseChoice<api::Specular>(args, "spec", "exact",
                                  {{"exact", api::Specular::Exact}, {"sg", api::Specular::SphericalGaussian}},
                                  &o.specular, err))
    return false;
  if (s->mode_name == "perm" && !parsePermSettings(args, s, err)) return false;
  long long v;
  if (!args.getInt("workers", 0, 256, 0, &v, err)) return false;
  o.workers = int(v);
  if (!parseChoice<api::Culling>(args, "cull", "full",
                                 {{"none", api::Culling::None}, {"tile", api::Culling::Tile},
                                  {"subtile", api::Culling::Subtile}, {"full", api::Culling::Full}},
                                 &o.culling, err) ||
      !parseDisabled(args, &o.disabled_optimisations, err))
    return false;
  if (args.has("isa")) {
    KernelIsa isa;
    if (!parseIsa(args.get("isa"), &isa)) {
      *err = "unknown --isa '" + args.get("isa") + "' (" + isaNameList() + ")";
      return false;
    }
    o.isa = args.get("isa");
  }
  if (!args.getInt("local-store", 4096, 1LL << 30, (long long)kDefaultLocalStoreBytes, &v, err)) return false;
  o.local_store_bytes = size_t(v);
  if (!args.getInt("overlay", 0, 1LL << 30, 0, &v, err)) return false;
  o.overlay_bytes = size_t(v);
  if (!args.getInt("tile-lights", 16, 65535, kDefaultTileLightCapacity, &v, err)) return false;
  o.tile_light_capacity = uint32_t(v);
  if (!parseNumber(args, "attenuation-cutoff", 0.0, 1.0, "a number in [0, 1]", &o.attenuation_cutoff, err) ||
      !parseNumber(args, "cone-max-nl", 0.0, std::nextafter(1.0, 0.0), "a number in [0, 1)", &o.normal_cone_max_nl, err))
    return false;
  if (s->reference && (o.attenuation_cutoff != 0.0 || o.normal_cone_max_nl != 0.0)) {
    *err = "--attenuation-cutoff and --cone-max-nl approximate the tile pipeline; --mode reference stays exact";
    return false;
  }
  return true;
}

}  // namespace tileshade::cli
