// cli/render_settings.cpp — parsing --mode, --spec, --workers, --cull, --disable, --isa and the
// local-store budget flags.
#include "cli/render_settings.h"

#include "cli/catalog_loading.h"

#include <cstdio>
#include <cstdlib>
#include <sstream>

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
      {"disable", "LIST", "optimisations to switch off: sky-skip, att-skip, lut, diffuse-fast (comma list)"},
      {"isa", "ISA", "kernel ISA: " + isaNameList() + " (default: the best this CPU runs)"},
      {"local-store", "BYTES", "bytes of each worker's local store (default 262144)"},
      {"overlay", "BYTES", "bytes of its overlay (code) area (default: the rest of the local store)"},
      {"tile-lights", "N", "lights one tile pass holds in the local store (default 512)"},
  };
  const std::vector<OptionSpec> catalog = catalogOptions();
  o.insert(o.begin() + 1, catalog.begin(), catalog.end());
  return o;
}

const char* defaultModeName() { return "perm"; }

bool parseRenderSettings(const Arguments& args, RenderSettings* s, std::string* err) {
  s->mode_name = args.get("mode", defaultModeName());
  if (s->mode_name == "reference") s->reference = true;
  else if (s->mode_name == "uber") s->runtime.mode = RenderMode::Uber;
  else if (s->mode_name == "perm") {
    s->runtime.mode = RenderMode::Perm;
    PermutationKey mode;
    mode.set(Feature::SpecSg, args.get("spec", "exact") == "sg");
    std::shared_ptr<Catalog> catalog;
    if (!loadCatalog(args, "render", mode, &catalog, err)) return false;
    s->runtime.catalog = catalog;
    s->runtime.strict = args.has("strict");
    s->runtime.group_by_key = !args.has("no-group");
    if (args.has("resident-slack")) {
      char* end = nullptr;
      const std::string v = args.get("resident-slack");
      const double f = std::strtod(v.c_str(), &end);
      if (v.empty() || *end != '\0' || !(f >= -1.0 && f <= 100.0)) {
        *err = "option --resident-slack: expected a number in [-1, 100], got '" + v + "'";
        return false;
      }
      s->runtime.resident_slack = float(f);
    }
    const std::string ev = args.get("eviction", "lru");
    if (ev == "lru") s->runtime.eviction = EvictionPolicy::Lru;
    else if (ev == "flush") s->runtime.eviction = EvictionPolicy::FlushAll;
    else {
      *err = "unknown --eviction '" + ev + "' (lru|flush)";
      return false;
    }
  } else {
    *err = "unknown --mode '" + s->mode_name + "' (reference|uber|perm)";
    return false;
  }
  const std::string spec = args.get("spec", "exact");
  if (spec == "exact") s->runtime.specular_sg = false;
  else if (spec == "sg") s->runtime.specular_sg = true;
  else {
    *err = "unknown --spec '" + spec + "' (exact|sg)";
    return false;
  }
  long long v;
  if (!args.getInt("workers", 0, 256, 0, &v, err)) return false;
  s->runtime.workers = int(v);
  const std::string cull = args.get("cull", "full");
  if (cull == "none") s->runtime.cull = CullMode::None;
  else if (cull == "tile") s->runtime.cull = CullMode::Tile;
  else if (cull == "subtile") s->runtime.cull = CullMode::Subtile;
  else if (cull == "full") s->runtime.cull = CullMode::Full;
  else {
    *err = "unknown --cull '" + cull + "' (none|tile|subtile|full)";
    return false;
  }
  if (args.has("disable")) {
    std::stringstream ss(args.get("disable"));
    std::string item;
    while (std::getline(ss, item, ',')) {
      if (item == "sky-skip") s->runtime.kernel_options &= ~TS_OPT_SKIP_SKY_QUADS;
      else if (item == "att-skip") s->runtime.kernel_options &= ~TS_OPT_ATT_SKIP;
      else if (item == "lut") s->runtime.kernel_options &= ~TS_OPT_LUT;
      else if (item == "diffuse-fast") s->runtime.kernel_options &= ~TS_OPT_DIFFUSE_FAST;
      else if (!item.empty()) {
        *err = "unknown optimisation '" + item + "' in --disable (sky-skip, att-skip, lut, diffuse-fast)";
        return false;
      }
    }
  }
  if (args.has("isa")) {
    if (!parseIsa(args.get("isa"), &s->runtime.isa)) {
      *err = "unknown --isa '" + args.get("isa") + "' (" + isaNameList() + ")";
      return false;
    }
    s->runtime.isa_forced = true;
  }
  if (!args.getInt("local-store", 4096, 1LL << 30, (long long)kDefaultLocalStoreBytes, &v, err)) return false;
  s->runtime.local_store_bytes = size_t(v);
  if (!args.getInt("overlay", 0, 1LL << 30, 0, &v, err)) return false;
  s->runtime.overlay_bytes = size_t(v);
  if (!args.getInt("tile-lights", 16, 65535, kDefaultTileLightCapacity, &v, err)) return false;
  s->runtime.tile_light_capacity = uint32_t(v);
  return true;
}

}  // namespace tileshade::cli
