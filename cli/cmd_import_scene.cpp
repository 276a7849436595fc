// cli/cmd_import_scene.cpp — `tileshade import-scene MODEL --out DIR`: OBJ/glTF models to G-buffer frames.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "cli/commands.h"
#include "scene_import/scene_importer.h"

namespace tileshade::cli {

namespace {

namespace fs = std::filesystem;

/// Writes every frame; on any failure removes what this call wrote (no partial output).
bool writeFrames(const fs::path& dir, const import::ImportResult& r, bool per_view, std::string* err) {
  std::vector<fs::path> written, made_dirs;
  std::error_code ec;
  auto undo = [&] {
    for (const fs::path& p : written) fs::remove(p, ec);
    for (auto it = made_dirs.rbegin(); it != made_dirs.rend(); ++it) fs::remove(*it, ec);
  };
  for (size_t i = 0; i < r.frames.size(); ++i) {
    fs::path d = dir;
    if (per_view) {
      char name[32];
      std::snprintf(name, sizeof name, "view_%03zu", i);
      d /= name;
      if (!fs::exists(d, ec)) {
        if (!fs::create_directory(d, ec)) {
          *err = d.string() + ": " + ec.message();
          undo();
          return false;
        }
        made_dirs.push_back(d);
      }
    }
    const fs::path g = d / "gbuffer.exr", l = d / "lights.json";
    if (!writeGBufferExr(g.string(), r.frames[i].gbuffer, err)) {
      undo();
      return false;
    }
    written.push_back(g);
    if (!writeLightsJson(l.string(), r.frames[i].lights, err)) {
      undo();
      return false;
    }
    written.push_back(l);
  }
  return true;
}

}  // namespace

int runImportScene(const Argv& argv) {
  const CommandSpec spec{
      "import-scene",
      "tileshade import-scene MODEL --out DIR [--width W --height H] [--camera eye,target,up,fov]\n"
      "       [--views K [--path orbit|inside]] [--lights N|FILE.json or --num-lights N] [--seed S] [--materials overrides.json]",
      "Ray-casts an OBJ (+MTL), .gltf or .glb model with Embree into the G-buffer of docs/formats.md and\n"
      "writes DIR/gbuffer.exr + DIR/lights.json, or DIR/view_000/... for --views K. Materials map to\n"
      "tileshade's six ids as docs/scene_import.md describes. Lights: the glTF's KHR_lights_punctual,\n"
      "else N seeded lights near the surfaces (default 256), or FILE.json. The same input and options\n"
      "always give the same bytes.",
      {{"out", "DIR", "output directory (created if missing)"},
       {"width", "W", "width in pixels (default 1280)"},
       {"height", "H", "height in pixels (default 720)"},
       {"camera", "E,T,U,FOV", "eye x,y,z, target x,y,z, up x,y,z, vertical fov in degrees"},
       {"views", "K", "write K views (DIR/view_000 ...) along --path"},
       {"path", "P", "orbit (around the bounds, default) or inside (an ellipse within them)"},
       {"lights", "N|FILE", "number of placed lights, or a lights JSON file"},
       {"num-lights", "N", "number of placed lights, as render and bench name it"},
       {"seed", "S", "light placement seed (default 1)"},
       {"materials", "FILE", "material overrides and OBJ group assignment (JSON)"}},
      1,
      1};
  Arguments args;
  if (int rc = handleParse(spec, args, argv); rc >= 0) return rc;
  const std::string cmd = "import-scene";
  if (!args.has("out")) return fail(cmd, "--out DIR is required");
  import::ImportOptions o;
  long long w, h, k, s;
  std::string err;
  if (!args.getInt("width", 1, 8192, o.width, &w, &err) || !args.getInt("height", 1, 8192, o.height, &h, &err) ||
      !args.getInt("views", 1, 1000, 1, &k, &err) || !args.getInt("seed", 0, (1LL << 62), 1, &s, &err))
    return fail(cmd, err);
  o.width = int(w);
  o.height = int(h);
  o.views = args.has("views") ? int(k) : 0;
  o.seed = uint64_t(s);
  if (args.has("path")) {
    const std::string p = args.get("path");
    if (p == "orbit") o.path = import::ViewPath::Orbit;
    else if (p == "inside") o.path = import::ViewPath::Inside;
    else return fail(cmd, "--path: expected orbit or inside (got '" + p + "')");
  }
  if (args.has("camera")) {
    if (args.has("views")) return fail(cmd, "give either --camera or --views, not both");
    import::ViewCamera c;
    if (!import::parseCameraSpec(args.get("camera"), &c, &err)) return fail(cmd, err);
    o.camera = c;
  }
  if (args.has("lights") && args.has("num-lights"))
    return fail(cmd, "give either --num-lights or --lights, not both");
  if (args.has("num-lights")) {
    long long n;
    if (!args.getInt("num-lights", 0, (long long)kMaxLights, 0, &n, &err)) return fail(cmd, err);
    o.num_lights = int(n);
  } else if (args.has("lights")) {
    const std::string l = args.get("lights");
    const bool number = !l.empty() && l.find_first_not_of("0123456789") == std::string::npos;
    if (number) {
      long long n;
      if (!args.getInt("lights", 0, (long long)kMaxLights, 0, &n, &err)) return fail(cmd, err);
      o.num_lights = int(n);
    } else {
      o.lights_file = l;
    }
  }
  o.materials_file = args.get("materials");

  const auto t0 = std::chrono::steady_clock::now();
  import::ImportResult r;
  if (!import::importScene(args.positionals()[0], o, &r, &err)) return fail(cmd, err);
  for (const std::string& warning : r.warnings) std::cerr << "tileshade import-scene: warning: " << warning << "\n";
  const fs::path dir = args.get("out");
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) return fail(cmd, dir.string() + ": " + ec.message());
  if (!writeFrames(dir, r, o.views >= 1, &err)) return fail(cmd, err);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::cout << "imported " << args.positionals()[0] << ": " << r.triangles << " triangles, " << r.materials
            << " materials, " << r.textures << " textures; " << r.frames.size() << " view(s) at " << o.width << "x"
            << o.height << ", " << (r.frames.empty() ? 0 : r.frames[0].lights.lights.size()) << " lights ("
            << r.lights_source << ") -> " << dir.string() << " in " << secs << " s\n";
  return 0;
}

}  // namespace tileshade::cli
