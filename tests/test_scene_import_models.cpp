// tests/test_scene_import_models.cpp — import-scene on tiny OBJ and glTF files with analytic G-buffers, and bad input.
#include <cmath>
#include <filesystem>

#include <catch2/catch.hpp>

#include "master_shader/shading_constants.h"
#include "scene/camera.h"
#include "scene_import/scene_importer.h"
#include "tests/import_test_files.h"
#include "tests/support/test_paths.h"

using namespace tileshade;
using namespace tileshade::import;

namespace {

/// sRGB code of a linear value, from the standard's formula (independent of the importer's table).
int srgbCode(double linear) {
  const double e = linear <= 0.0031308 ? 12.92 * linear : 1.055 * std::pow(linear, 1.0 / 2.4) - 0.055;
  return int(std::lround(e * 255.0));
}

ImportOptions frontCamera(int w, int h) {
  ImportOptions o;
  o.width = w;
  o.height = h;
  o.camera = ViewCamera{{0, 0, 0}, {0, 0, -1}, {0, 1, 0}, 60.0};
  o.num_lights = 4;
  return o;
}

uint32_t byteOf(uint32_t word, int b) { return (word >> (8 * b)) & 0xFFu; }

std::string importError(const std::string& model, const ImportOptions& o = frontCamera(8, 8)) {
  ImportResult r;
  std::string err;
  const bool ok = importScene(model, o, &r, &err);
  CHECK_FALSE(ok);
  CHECK(r.frames.empty());
  return err;
}

}  // namespace

TEST_CASE("an OBJ quad facing the camera gives its depth, normal, albedo, specular and smoothness", "[import]") {
  const std::string dir = test::scratchDir("import_quad");
  test::writeText(dir + "/quad.mtl", "newmtl wall\nKd 0.2 0.1 0.05\nKs 0.5 0.5 0.5\nNs 64\n");
  test::writeText(dir + "/quad.obj", test::quadObj(-5.0, 20.0, 1.0, "quad.mtl", "wall"));
  ImportResult r;
  std::string err;
  REQUIRE(importScene(dir + "/quad.obj", frontCamera(32, 18), &r, &err));
  REQUIRE(r.frames.size() == 1);
  const GBuffer& g = r.frames[0].gbuffer;
  CameraRelative cam;
  REQUIRE(makeCameraRelative(g.camera, &cam, &err));
  for (int y = 0; y < g.height; ++y)
    for (int x = 0; x < g.width; ++x) {
      const size_t i = g.index(x, y);
      REQUIRE(g.z[i] < kSkyThreshold);
      // The camera sits at the origin, so the camera-relative position is the world position: z = -5.
      const glm::dvec3 p = reconstructPosition(cam, x, y, g.width, g.height, g.z[i] >> 8);
      CHECK(std::fabs(p.z + 5.0) < 5e-3);
      CHECK(byteOf(g.gb0[i], 0) == 128);  // normal (0, 0, 1) -> bytes (127.5, 127.5, 255)
      CHECK(byteOf(g.gb0[i], 1) == 128);
      CHECK(byteOf(g.gb0[i], 2) == 255);
      CHECK(int(byteOf(g.gb1[i], 0)) == srgbCode(0.2));
      CHECK(int(byteOf(g.gb1[i], 1)) == srgbCode(0.1));
      CHECK(int(byteOf(g.gb1[i], 2)) == srgbCode(0.05));
      CHECK(byteOf(g.gb1[i], 3) == 128);  // Ks 0.5 -> f0 0.5
      // Ns 64 = 2^(1 + 10 s) -> s = 0.5 -> byte 128 (127.5 rounds to even-up 128)
      CHECK(byteOf(g.gb0[i], 3) == 128);
      CHECK(byteOf(g.gb2[i], 3) == TS_MATERIAL_STANDARD);
    }
  CHECK(r.frames[0].lights.lights.size() == 4);
}

TEST_CASE("a glTF cube seen by its own camera gives depth 4, normal +z and a metallic material", "[import]") {
  const std::string dir = test::scratchDir("import_cube");
  test::writeCubeGltf(dir, "cube", test::CubeGltf{});
  ImportOptions o;
  o.width = 33;
  o.height = 33;
  o.num_lights = 0;
  ImportResult r;
  std::string err;
  REQUIRE(importScene(dir + "/cube.gltf", o, &r, &err));
  REQUIRE(r.frames.size() == 1);
  const GBuffer& g = r.frames[0].gbuffer;
  CameraRelative cam;
  REQUIRE(makeCameraRelative(g.camera, &cam, &err));
  CHECK(std::fabs(cam.position.z - 5.0) < 1e-6);  // the glTF camera node's translation
  const size_t c = g.index(16, 16);
  REQUIRE(g.z[c] < kSkyThreshold);
  const glm::dvec3 p = reconstructPosition(cam, 16, 16, g.width, g.height, g.z[c] >> 8);
  CHECK(std::fabs(p.z + 4.0) < 1e-3);  // front face z = 1, eye z = 5
  CHECK(std::fabs(p.x) < 1e-3);
  CHECK(byteOf(g.gb0[c], 2) == 255);
  CHECK(byteOf(g.gb2[c], 3) == TS_MATERIAL_METALLIC);
  CHECK(int(byteOf(g.gb1[c], 0)) == srgbCode(0.8));
  // roughness 0.5 -> Blinn-Phong n = 2 / 0.5^4 - 2 = 30 -> s = (log2 30 - 1) / 10
  CHECK(int(byteOf(g.gb0[c], 3)) == int(std::lround((std::log2(30.0) - 1.0) / 10.0 * 255.0)));
  // yfov 0.6 rad: the cube's half-width 1 at distance 4 spans tan^-1(1/4) < 0.3 rad, so corners are sky.
  CHECK(g.z[g.index(0, 0)] >= kSkyThreshold);
}

TEST_CASE("a distant checkerboard texture filters to its linear mean instead of aliasing", "[import]") {
  const std::string dir = test::scratchDir("import_checker");
  test::writeCheckerPpm(dir + "/checker.ppm", 256);
  test::writeText(dir + "/far.mtl", "newmtl checker\nKd 1 1 1\nmap_Kd checker.ppm\n");
  // 80 repeats of 256 texels over an 80-unit quad at distance 50 (it fills the 60-degree view),
  // seen by 16x16 pixels: about 920 texels across each pixel.
  test::writeText(dir + "/far.obj", test::quadObj(-50.0, 40.0, 80.0, "far.mtl", "checker"));
  ImportResult r;
  std::string err;
  REQUIRE(importScene(dir + "/far.obj", frontCamera(16, 16), &r, &err));
  const GBuffer& g = r.frames[0].gbuffer;
  const int mean = srgbCode(0.5);  // the linear average of black and white
  for (size_t i = 0; i < g.pixelCount(); ++i) {
    REQUIRE(g.z[i] < kSkyThreshold);
    CHECK(std::abs(int(byteOf(g.gb1[i], 0)) - mean) <= 2);
  }
}

TEST_CASE("a missing texture is a warning and the material colour", "[import]") {
  const std::string dir = test::scratchDir("import_missing_tex");
  test::writeText(dir + "/m.mtl", "newmtl wall\nKd 0.2 0.2 0.2\nmap_Kd nowhere.png\n");
  test::writeText(dir + "/m.obj", test::quadObj(-5.0, 20.0, 1.0, "m.mtl", "wall"));
  ImportResult r;
  std::string err;
  REQUIRE(importScene(dir + "/m.obj", frontCamera(8, 8), &r, &err));
  bool warned = false;
  for (const std::string& w : r.warnings) warned |= w.find("nowhere.png") != std::string::npos;
  CHECK(warned);
  CHECK(int(byteOf(r.frames[0].gbuffer.gb1[0], 0)) == srgbCode(0.2));
}

TEST_CASE("the same model and options import to the same bytes", "[import]") {
  const std::string dir = test::scratchDir("import_determinism");
  test::writeCubeGltf(dir, "cube", test::CubeGltf{});
  ImportOptions o;
  o.width = 40;
  o.height = 30;
  o.views = 3;
  o.num_lights = 50;
  ImportResult a, b;
  std::string err;
  REQUIRE(importScene(dir + "/cube.gltf", o, &a, &err));
  REQUIRE(importScene(dir + "/cube.gltf", o, &b, &err));
  REQUIRE(a.frames.size() == 3);
  for (size_t v = 0; v < 3; ++v) {
    CHECK(a.frames[v].gbuffer.gb0 == b.frames[v].gbuffer.gb0);
    CHECK(a.frames[v].gbuffer.gb1 == b.frames[v].gbuffer.gb1);
    CHECK(a.frames[v].gbuffer.z == b.frames[v].gbuffer.z);
    CHECK(lightsToJson(a.frames[v].lights) == lightsToJson(b.frames[v].lights));
  }
  CHECK(a.frames[0].gbuffer.z != a.frames[1].gbuffer.z);  // the orbit really moved the camera
}

TEST_CASE("malformed models are refused with a message naming the problem", "[import]") {
  const std::string dir = test::scratchDir("import_bad");
  SECTION("truncated glTF JSON") {
    test::writeText(dir + "/t.gltf", R"({"asset":{"version":"2.0"},"meshes":[{"primitives":[{"attr)");
    CHECK_THAT(importError(dir + "/t.gltf"), Catch::Contains("t.gltf") && Catch::Contains("not a valid glTF"));
  }
  SECTION("glTF buffer shorter than its accessors") {
    test::CubeGltf c;
    c.bin_bytes = 400;
    test::writeCubeGltf(dir, "short", c);
    CHECK_THAT(importError(dir + "/short.gltf"), Catch::Contains("short.gltf"));
  }
  SECTION("glTF index out of range") {
    test::CubeGltf c;
    c.index_override = 99;
    test::writeCubeGltf(dir, "idx", c);
    CHECK_THAT(importError(dir + "/idx.gltf"), Catch::Contains("index 99 out of range"));
  }
  SECTION("glTF NaN vertex") {
    test::CubeGltf c;
    c.nan_vertex = true;
    test::writeCubeGltf(dir, "nan", c);
    CHECK_THAT(importError(dir + "/nan.gltf"), Catch::Contains("not finite"));
  }
  SECTION("OBJ NaN vertex") {
    test::writeText(dir + "/nan.obj", "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n");
    CHECK_THAT(importError(dir + "/nan.obj"), Catch::Contains("nan.obj: line 2: vertex coordinate is not finite"));
  }
  SECTION("OBJ without faces") {
    test::writeText(dir + "/empty.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n");
    CHECK_THAT(importError(dir + "/empty.obj"), Catch::Contains("empty.obj: the model has no triangles"));
  }
  SECTION("OBJ face index out of range") {
    test::writeText(dir + "/oob.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n");
    CHECK_THAT(importError(dir + "/oob.obj"), Catch::Contains("out of range"));
  }
  SECTION("OBJ with only degenerate triangles") {
    test::writeText(dir + "/deg.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 3\nf 2 3 1\n");
    CHECK_THAT(importError(dir + "/deg.obj"), Catch::Contains("degenerate"));
  }
  SECTION("OBJ with absurd coordinates") {
    test::writeText(dir + "/huge.obj", "v 0 0 0\nv 1e12 0 0\nv 0 1 0\nf 1 2 3\n");
    CHECK_THAT(importError(dir + "/huge.obj"), Catch::Contains("absurdly large"));
  }
  SECTION("unknown extension") {
    test::writeText(dir + "/m.fbx", "x");
    CHECK_THAT(importError(dir + "/m.fbx"), Catch::Contains("unknown model format"));
  }
  SECTION("material overrides with an unknown field") {
    test::writeText(dir + "/q.obj", test::quadObj(-5.0, 20.0, 1.0, "", ""));
    test::writeText(dir + "/o.json", R"J({"materials":{"(default)":{"smoothnes":0.5}}})J");
    ImportOptions o = frontCamera(8, 8);
    o.materials_file = dir + "/o.json";
    CHECK_THAT(importError(dir + "/q.obj", o), Catch::Contains("o.json") && Catch::Contains("'smoothnes'"));
  }
}

TEST_CASE("a few degenerate triangles among many are dropped with a warning", "[import]") {
  const std::string dir = test::scratchDir("import_few_degenerate");
  std::string obj = test::quadObj(-5.0, 20.0, 1.0, "", "");
  obj += "v 0 0 -6\nv 1 0 -6\nv 2 0 -6\n";
  std::string faces;
  for (int i = 0; i < 200; ++i) faces += "f 1 2 3\n";  // 200 good triangles (duplicates of the quad's first)
  obj += faces + "f 5 6 7\n";                       // and one with collinear corners
  test::writeText(dir + "/few.obj", obj);
  ImportResult r;
  std::string err;
  REQUIRE(importScene(dir + "/few.obj", frontCamera(8, 8), &r, &err));
  CHECK(r.triangles == 202);
  bool warned = false;
  for (const std::string& w : r.warnings) warned |= w.find("dropped 1 degenerate") != std::string::npos;
  CHECK(warned);
}

TEST_CASE("material overrides assign OBJ groups and replace fields by material name", "[import]") {
  const std::string dir = test::scratchDir("import_overrides");
  test::writeText(dir + "/g.mtl", "newmtl stone\nKd 0.3 0.3 0.3\nnewmtl gold\nKd 0.9 0.7 0.2\n");
  std::string obj = "mtllib g.mtl\ng wall\n" + test::quadObj(-5.0, 20.0, 1.0, "", "");
  test::writeText(dir + "/g.obj", obj);
  test::writeText(dir + "/o.json",
                  R"({"groups":{"wall":"gold"},"materials":{"gold":{"material":"metallic","smoothness":1.0}}})");
  ImportOptions o = frontCamera(8, 8);
  o.materials_file = dir + "/o.json";
  ImportResult r;
  std::string err;
  REQUIRE(importScene(dir + "/g.obj", o, &r, &err));
  const GBuffer& g = r.frames[0].gbuffer;
  CHECK(byteOf(g.gb2[0], 3) == TS_MATERIAL_METALLIC);
  CHECK(byteOf(g.gb0[0], 3) == 255);
  CHECK(int(byteOf(g.gb1[0], 0)) == srgbCode(0.9));
}
