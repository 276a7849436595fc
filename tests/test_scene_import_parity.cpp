// tests/test_scene_import_parity.cpp — imported real scenes (../shared/data): perm == uber, uber vs reference.
#include <cstdlib>
#include <filesystem>

#include <catch2/catch.hpp>

#include "scene_import/scene_importer.h"
#include "tests/pipeline_helpers.h"
#include "tests/support/test_paths.h"

using namespace tileshade;
using namespace tileshade::import;
using namespace tileshade::pipeline;

namespace fs = std::filesystem;

namespace {

/// Sponza's OBJ ships zipped: unpack it into the scratch area and link (not copy) its MTL and
/// textures beside it. Returns "" (and says why) when the data or unzip is missing.
std::string unpackSponza(std::string* why) {
  const fs::path src = fs::path(test::sharedDataDir()) / "scenes" / "sponza";
  if (!fs::exists(src / "sponza_obj.zip")) {
    *why = "SKIPPED: " + src.string() + "/sponza_obj.zip is absent (third-party data not present)";
    return "";
  }
  if (std::system("command -v unzip >/dev/null 2>&1") != 0) {
    *why = "SKIPPED: unzip is not installed";
    return "";
  }
  const std::string dir = test::scratchDir("import_sponza");
  const std::string cmd = "unzip -q -o '" + (src / "sponza_obj.zip").string() + "' -d '" + dir + "'";
  if (std::system(cmd.c_str()) != 0) {
    *why = "unzip failed: " + cmd;
    return "";
  }
  fs::create_symlink(src / "sponza.mtl", fs::path(dir) / "sponza.mtl");
  fs::create_directory_symlink(src / "textures", fs::path(dir) / "textures");
  return dir + "/sponza.obj";
}

void checkViews(const std::string& model, ImportOptions o, const std::string& label) {
  ImportResult r;
  std::string err;
  INFO(err);
  REQUIRE(importScene(model, o, &r, &err));
  REQUIRE(r.frames.size() == size_t(o.views));
  for (size_t v = 0; v < r.frames.size(); ++v) {
    DYNAMIC_SECTION(label << " view " << v) {
      const Scene& s = r.frames[v];
      int64_t geometry = 0;
      for (uint32_t z : s.gbuffer.z) geometry += z < kSkyThreshold;
      CHECK(geometry > int64_t(s.gbuffer.pixelCount()) / 10);  // the view sees the model
      const Rendered both = renderBoth(s.gbuffer, s.lights);     // renderUber also checks perm == uber
      WARN(label << " view " << v << ": uber vs reference p99 rel " << both.cmp.p99_rel << ", max rel "
                 << both.cmp.max_rel << ", pixels above floor " << both.cmp.pixels_above_floor);
      checkClose(both);
      CHECK(both.cmp.pixels_above_floor > geometry / 4);
    }
  }
}

}  // namespace

TEST_CASE("imported metal-rough spheres: perm equals uber and uber matches the reference from 2 views", "[import]") {
  const fs::path model = fs::path(test::sharedDataDir()) / "scenes" / "metal-rough-spheres" / "MetalRoughSpheresNoTextures.gltf";
  if (!fs::exists(model)) {
    WARN("SKIPPED: " << model.string() << " is absent (third-party data not present)");
    return;
  }
  ImportOptions o;
  o.width = 320;
  o.height = 180;
  o.views = 2;
  o.num_lights = 200;
  checkViews(model.string(), o, "spheres");
}

TEST_CASE("imported Sponza: perm equals uber and uber matches the reference from 2 interior views", "[import]") {
  std::string why;
  const std::string model = unpackSponza(&why);
  if (model.empty()) {
    WARN(why);
    REQUIRE(why.rfind("SKIPPED", 0) == 0);
    return;
  }
  ImportOptions o;
  o.width = 320;
  o.height = 180;
  o.views = 2;
  o.path = ViewPath::Inside;
  o.num_lights = 300;
  checkViews(model, o, "sponza");
}
