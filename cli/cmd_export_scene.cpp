// cli/cmd_export_scene.cpp — `tileshade export-scene --out DIR`: the built-in scene as files.
#include <filesystem>
#include <iostream>

#include "cli/commands.h"

namespace tileshade::cli {

int runExportScene(const Argv& argv) {
  const CommandSpec spec{
      "export-scene",
      "tileshade export-scene --out DIR [--width W --height H --num-lights N --seed S]",
      "Writes the built-in default scene as DIR/gbuffer.exr and DIR/lights.json (formats in\n"
      "docs/formats.md). The same parameters always give the same bytes.",
      {{"out", "DIR", "output directory (created if missing)"},
       {"width", "W", "width in pixels (default 1280)"},
       {"height", "H", "height in pixels (default 720)"},
       {"num-lights", "N", "number of lights (default 1024), as render and bench name it"},
       {"lights", "N", "the same as --num-lights"},
       {"seed", "S", "random seed (default 1)"}},
      0,
      0};
  Arguments args;
  if (int rc = handleParse(spec, args, argv); rc >= 0) return rc;
  if (!args.has("out")) return fail("export-scene", "--out DIR is required");
  DefaultSceneParams p;
  long long w, h, n, s;
  std::string err;
  if (args.has("lights") && args.has("num-lights"))
    return fail("export-scene", "give either --num-lights or --lights, not both");
  const char* count = args.has("lights") ? "lights" : "num-lights";
  if (!args.getInt("width", 1, 16384, p.width, &w, &err) ||
      !args.getInt("height", 1, 16384, p.height, &h, &err) ||
      !args.getInt(count, 0, 65536, p.num_lights, &n, &err) ||
      !args.getInt("seed", 0, (1LL << 62), (long long)p.seed, &s, &err))
    return fail("export-scene", err);
  // Checked before the scene is generated (which would cost its whole time and memory first).
  if (std::string why = gbufferSizeProblem(w, h); !why.empty())
    return fail("export-scene", "--width " + std::to_string(w) + " --height " + std::to_string(h) + ": " + why);
  p.width = int(w);
  p.height = int(h);
  p.num_lights = int(n);
  p.seed = uint64_t(s);
  const std::filesystem::path dir = args.get("out");
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) return fail("export-scene", dir.string() + ": " + ec.message());
  const Scene scene = makeDefaultScene(p);
  const std::string gpath = (dir / "gbuffer.exr").string(), lpath = (dir / "lights.json").string();
  OutputTransaction outputs;  // both files or neither
  if (!outputs.stage(gpath, gbufferExrWriter(scene.gbuffer), &err) ||
      !outputs.stage(lpath, lightsToJson(scene.lights), &err) || !outputs.commitAll(&err))
    return fail("export-scene", err);
  std::cout << "wrote " << gpath << " (" << p.width << "x" << p.height << ") and " << lpath << " ("
            << scene.lights.lights.size() << " lights)\n";
  return 0;
}

}  // namespace tileshade::cli
