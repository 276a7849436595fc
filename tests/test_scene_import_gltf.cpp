// tests/test_scene_import_gltf.cpp — glTF written by tinygltf itself: .glb equals .gltf, KHR_lights_punctual, the metallic-roughness, occlusion, emissive and alpha-mask textures, placed lights.
#include <cmath>
#include <numbers>

#include <catch2/catch.hpp>
#include <tiny_gltf.h>

#include "master_shader/shading_constants.h"
#include "scene_import/scene_importer.h"
#include "tests/support/test_paths.h"

using namespace tileshade;
using namespace tileshade::import;

namespace {

uint32_t byteOf(uint32_t word, int b) { return (word >> (8 * b)) & 0xFFu; }

double srgbDecode(double code) { return code <= 0.04045 ? code / 12.92 : std::pow((code + 0.055) / 1.055, 2.4); }
int srgbCode(double linear) {
  const double e = linear <= 0.0031308 ? 12.92 * linear : 1.055 * std::pow(linear, 1.0 / 2.4) - 0.055;
  return int(std::lround(e * 255.0));
}
int unorm(double x) { return int(std::lround(x * 255.0)); }

/// Appends raw bytes to buffer 0 as a new bufferView + accessor; returns the accessor index.
int addAccessor(tinygltf::Model& m, const void* data, size_t bytes, size_t count, int type, int component,
                int target) {
  auto& buf = m.buffers[0].data;
  while (buf.size() % 4) buf.push_back(0);
  tinygltf::BufferView v;
  v.buffer = 0;
  v.byteOffset = buf.size();
  v.byteLength = bytes;
  v.target = target;
  const auto* p = static_cast<const unsigned char*>(data);
  buf.insert(buf.end(), p, p + bytes);
  m.bufferViews.push_back(v);
  tinygltf::Accessor a;
  a.bufferView = int(m.bufferViews.size() - 1);
  a.componentType = component;
  a.count = count;
  a.type = type;
  m.accessors.push_back(a);
  return int(m.accessors.size() - 1);
}

/// A quad in the plane z = 0, x in [x0, x1], y in [-1, 1], facing +z, as one mesh with `material`.
int addQuad(tinygltf::Model& m, float x0, float x1, int material) {
  const float pos[] = {x0, -1, 0, x1, -1, 0, x1, 1, 0, x0, 1, 0};
  const float nrm[] = {0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1};
  const float uv[] = {0, 1, 1, 1, 1, 0, 0, 0};
  const uint16_t idx[] = {0, 1, 2, 0, 2, 3};
  tinygltf::Accessor* a;
  tinygltf::Primitive prim;
  prim.attributes["POSITION"] = addAccessor(m, pos, sizeof pos, 4, TINYGLTF_TYPE_VEC3, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TARGET_ARRAY_BUFFER);
  a = &m.accessors.back();
  a->minValues = {x0, -1, 0};
  a->maxValues = {x1, 1, 0};
  prim.attributes["NORMAL"] = addAccessor(m, nrm, sizeof nrm, 4, TINYGLTF_TYPE_VEC3, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TARGET_ARRAY_BUFFER);
  prim.attributes["TEXCOORD_0"] = addAccessor(m, uv, sizeof uv, 4, TINYGLTF_TYPE_VEC2, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TARGET_ARRAY_BUFFER);
  prim.indices = addAccessor(m, idx, sizeof idx, 6, TINYGLTF_TYPE_SCALAR, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT, TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
  prim.material = material;
  prim.mode = TINYGLTF_MODE_TRIANGLES;
  tinygltf::Mesh mesh;
  mesh.name = "quad" + std::to_string(material);
  mesh.primitives.push_back(prim);
  m.meshes.push_back(mesh);
  tinygltf::Node node;
  node.mesh = int(m.meshes.size() - 1);
  m.nodes.push_back(node);
  return int(m.nodes.size() - 1);
}

/// A 4x4 texture of one RGBA colour (uniform, so filtering cannot change it); returns its texture index.
int addUniformTexture(tinygltf::Model& m, const std::string& name, uint8_t r, uint8_t g, uint8_t b) {
  tinygltf::Image img;
  img.name = name;
  img.uri = name + ".png";
  img.width = img.height = 4;
  img.component = 4;
  img.bits = 8;
  img.pixel_type = TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE;
  for (int i = 0; i < 16; ++i) img.image.insert(img.image.end(), {r, g, b, 255});
  m.images.push_back(img);
  tinygltf::Texture t;
  t.source = int(m.images.size() - 1);
  m.textures.push_back(t);
  return int(m.textures.size() - 1);
}

int addLightNode(tinygltf::Model& m, int light, std::vector<double> translation, std::vector<double> rotation) {
  tinygltf::Node n;
  n.name = "light" + std::to_string(light);
  n.translation = std::move(translation);
  n.rotation = std::move(rotation);
  tinygltf::Value::Object ext;
  ext["light"] = tinygltf::Value(light);
  n.extensions["KHR_lights_punctual"] = tinygltf::Value(ext);
  m.nodes.push_back(n);
  return int(m.nodes.size() - 1);
}

/// Left quad (x < 0): metallicFactor 1 and roughnessFactor 1, a metallic-roughness texture of
/// G 128, B 0 (so roughness 128/255, metallic 0) and an occlusion texture of R 102 (0.4).
/// Right quad (x > 0): emissiveFactor (1, 0.5, 0.25) times an sRGB emissive texture (255, 128, 0).
/// A camera at (0, 0, 3) looking down -z; a point light, a spot light and a directional light.
tinygltf::Model texturedScene(bool with_textures) {
  tinygltf::Model m;
  m.asset.version = "2.0";
  m.asset.generator = "tileshade tests";
  m.buffers.resize(1);
  tinygltf::Material left;
  left.name = "metal_rough_textured";
  left.pbrMetallicRoughness.baseColorFactor = {0.8, 0.6, 0.4, 1.0};
  left.pbrMetallicRoughness.metallicFactor = 1.0;
  left.pbrMetallicRoughness.roughnessFactor = 1.0;
  tinygltf::Material right;
  right.name = "emissive_textured";
  right.pbrMetallicRoughness.baseColorFactor = {0.3, 0.3, 0.3, 1.0};
  right.pbrMetallicRoughness.metallicFactor = 0.0;
  right.pbrMetallicRoughness.roughnessFactor = 0.5;
  right.emissiveFactor = {1.0, 0.5, 0.25};
  if (with_textures) {
    left.pbrMetallicRoughness.metallicRoughnessTexture.index = addUniformTexture(m, "metal_rough", 0, 128, 0);
    left.occlusionTexture.index = addUniformTexture(m, "occlusion", 102, 102, 102);
    right.emissiveTexture.index = addUniformTexture(m, "emissive", 255, 128, 0);
  }
  m.materials = {left, right};
  tinygltf::Scene scene;
  scene.nodes.push_back(addQuad(m, -1, 0, 0));
  scene.nodes.push_back(addQuad(m, 0, 1, 1));
  tinygltf::Camera cam;
  cam.type = "perspective";
  cam.perspective.yfov = 0.5;
  cam.perspective.aspectRatio = 1.0;
  cam.perspective.znear = 0.1;
  cam.perspective.zfar = 100;
  m.cameras.push_back(cam);
  tinygltf::Node cn;
  cn.camera = 0;
  cn.translation = {0, 0, 3};
  m.nodes.push_back(cn);
  scene.nodes.push_back(int(m.nodes.size() - 1));
  tinygltf::Light point;
  point.type = "point";
  point.color = {1.0, 0.8, 0.6};
  point.intensity = 20;
  point.range = 5;
  tinygltf::Light spot;
  spot.type = "spot";
  spot.color = {0.5, 0.5, 1.0};
  spot.intensity = 8;
  spot.range = 0;  // infinite
  spot.spot.innerConeAngle = 0.2;
  spot.spot.outerConeAngle = 0.5;
  tinygltf::Light sun;
  sun.type = "directional";
  sun.intensity = 3;
  m.lights = {point, spot, sun};
  const double s = std::sqrt(0.5);
  scene.nodes.push_back(addLightNode(m, 0, {0.25, 0.5, 1.0}, {}));
  scene.nodes.push_back(addLightNode(m, 1, {-0.5, 0.0, 2.0}, {s, 0, 0, s}));  // 90 deg about x: -z -> +y
  scene.nodes.push_back(addLightNode(m, 2, {0, 5, 0}, {}));
  m.scenes.push_back(scene);
  m.defaultScene = 0;
  return m;
}

std::string writeScene(const tinygltf::Model& m, const std::string& dir, const std::string& file, bool binary) {
  tinygltf::TinyGLTF writer;
  const std::string path = dir + "/" + file;
  REQUIRE(writer.WriteGltfSceneToFile(&m, path, /*embedImages=*/true, /*embedBuffers=*/true, /*pretty=*/true, binary));
  return path;
}

ImportResult importFile(const std::string& path) {
  ImportOptions o;
  o.width = 16;
  o.height = 16;
  ImportResult r;
  std::string err;
  const bool ok = importScene(path, o, &r, &err);
  INFO(err);
  REQUIRE(ok);
  REQUIRE(r.frames.size() == 1);
  return r;
}

// Pixel columns 0-7 see the left quad, 8-15 the right one (the camera is centred on x = 0).
constexpr int kLeftX = 3, kRightX = 12, kRowY = 8;

}  // namespace

TEST_CASE("a .glb written by tinygltf imports to the same G-buffer and lights, byte for byte, as the same scene's .gltf", "[import]") {
  const std::string dir = test::scratchDir("import_glb");
  const tinygltf::Model m = texturedScene(true);
  const ImportResult a = importFile(writeScene(m, dir, "scene.gltf", false));
  const ImportResult b = importFile(writeScene(m, dir, "scene.glb", true));
  const GBuffer& ga = a.frames[0].gbuffer;
  const GBuffer& gb = b.frames[0].gbuffer;
  CHECK(ga.gb0 == gb.gb0);
  CHECK(ga.gb1 == gb.gb1);
  CHECK(ga.gb2 == gb.gb2);
  CHECK(ga.gb3 == gb.gb3);
  CHECK(ga.z == gb.z);
  CHECK(lightsToJson(a.frames[0].lights) == lightsToJson(b.frames[0].lights));
  CHECK(a.textures == 3);
  CHECK(b.textures == 3);
  // Not vacuous: both really saw the quads (no sky at the sampled pixels) and the lights.
  CHECK(gb.z[gb.index(kLeftX, kRowY)] < kSkyThreshold);
  CHECK(b.frames[0].lights.lights.size() == 2);
}

TEST_CASE("KHR_lights_punctual point and spot lights import at their nodes with glTF colour, intensity, range and cone angles", "[import]") {
  const std::string dir = test::scratchDir("import_khr_lights");
  const ImportResult r = importFile(writeScene(texturedScene(false), dir, "lights.glb", true));
  CHECK(r.lights_source == "model (KHR_lights_punctual)");
  const std::vector<Light>& L = r.frames[0].lights.lights;
  REQUIRE(L.size() == 2);  // the directional light has no tileshade equivalent
  bool warned = false;
  for (const std::string& w : r.warnings) warned |= w.find("directional") != std::string::npos;
  CHECK(warned);
  const Light& p = L[0];
  CHECK(p.type == LightType::Point);
  CHECK(p.position.x == Approx(0.25));
  CHECK(p.position.y == Approx(0.5));
  CHECK(p.position.z == Approx(1.0));
  CHECK(p.color.y == Approx(0.8));
  CHECK(p.color.z == Approx(0.6));
  CHECK(p.intensity == Approx(20));  // candela: the numerator of 1/d^2 in both
  CHECK(p.radius == Approx(5));      // the glTF range
  const Light& s = L[1];
  CHECK(s.type == LightType::Spot);
  CHECK(s.position.x == Approx(-0.5));
  CHECK(s.position.z == Approx(2.0));
  // The node's -z axis turned 90 degrees about x points along +y.
  CHECK(s.direction.x == Approx(0.0).margin(1e-9));
  CHECK(s.direction.y == Approx(1.0));
  CHECK(s.direction.z == Approx(0.0).margin(1e-9));
  CHECK(s.inner_angle_deg == Approx(0.2 * 180.0 / std::numbers::pi));
  CHECK(s.outer_angle_deg == Approx(0.5 * 180.0 / std::numbers::pi));
  // Range 0 (infinite): the distance where intensity / d^2 falls to 1/1000, sqrt(8 x 1000).
  CHECK(s.radius == Approx(std::sqrt(8000.0)));
}

TEST_CASE("glTF metallic-roughness, occlusion and emissive textures change material id, smoothness, sky visibility and emission per pixel", "[import]") {
  const std::string dir = test::scratchDir("import_gltf_textures");
  const ImportResult tex = importFile(writeScene(texturedScene(true), dir, "tex.gltf", false));
  const ImportResult plain = importFile(writeScene(texturedScene(false), dir, "plain.gltf", false));
  const GBuffer& g = tex.frames[0].gbuffer;
  const GBuffer& p = plain.frames[0].gbuffer;
  const size_t l = g.index(kLeftX, kRowY), rt = g.index(kRightX, kRowY);
  REQUIRE(g.z[l] < kSkyThreshold);
  REQUIRE(g.z[rt] < kSkyThreshold);

  // Left, factors only: metallic 1 -> metallic, roughness 1 -> smoothness 0.
  CHECK(byteOf(p.gb2[l], 3) == TS_MATERIAL_METALLIC);
  CHECK(byteOf(p.gb0[l], 3) == 0);
  // Left, textured: metallic 1 x B 0 = 0 -> standard; roughness 1 x 128/255; f0 0.04; albedo 0.8.
  CHECK(byteOf(g.gb2[l], 3) == TS_MATERIAL_STANDARD);
  const double r = 128.0 / 255.0, n = 2.0 / (r * r * r * r) - 2.0;
  CHECK(std::abs(int(byteOf(g.gb0[l], 3)) - unorm((std::log2(n) - 1.0) / 10.0)) <= 1);
  CHECK(int(byteOf(g.gb1[l], 3)) == unorm(0.04));
  CHECK(int(byteOf(g.gb1[l], 0)) == srgbCode(0.8));
  // Occlusion R 102/255 = 0.4 multiplies the sky visibility of a +z surface under open sky
  // (0.5 + 0.5 n.y = 0.5): 0.2 instead of 0.5.
  CHECK(std::abs(int(byteOf(p.gb2[l], 0)) - unorm(0.5)) <= 1);
  CHECK(std::abs(int(byteOf(g.gb2[l], 0)) - unorm(0.5 * 102.0 / 255.0)) <= 1);
  CHECK(byteOf(g.gb3[l], 0) < byteOf(p.gb3[l], 0));  // less sky irradiance too

  // Right: emissive either way; emission = factor x texel (linear): (1, 0.5 x dec(128), 0).
  CHECK(byteOf(p.gb2[rt], 3) == TS_MATERIAL_EMISSIVE);
  CHECK(byteOf(g.gb2[rt], 3) == TS_MATERIAL_EMISSIVE);
  CHECK(int(byteOf(p.gb1[rt], 2)) == srgbCode(0.25));  // factor only: the hue (1, 0.5, 0.25)
  CHECK(int(byteOf(g.gb1[rt], 0)) == 255);
  CHECK(std::abs(int(byteOf(g.gb1[rt], 1)) - srgbCode(0.5 * srgbDecode(128.0 / 255.0))) <= 1);
  CHECK(int(byteOf(g.gb1[rt], 2)) == 0);
  CHECK(int(byteOf(g.gb2[rt], 2)) == unorm(1.0 / TS_EMISSIVE_SCALE));  // max component 1, over the scale
}

namespace {

/// A MASK quad at z = 0 whose base texture has alpha `alpha` everywhere, in front of an opaque
/// quad at z = -1; the glTF camera at (0, 0, 3) as above; no lights.
tinygltf::Model maskedScene(uint8_t alpha) {
  tinygltf::Model m;
  m.asset.version = "2.0";
  m.buffers.resize(1);
  tinygltf::Material leaf;
  leaf.name = "leaf";
  leaf.alphaMode = "MASK";
  leaf.alphaCutoff = 0.5;
  leaf.pbrMetallicRoughness.baseColorFactor = {0.2, 0.6, 0.1, 1.0};
  leaf.pbrMetallicRoughness.metallicFactor = 0.0;
  leaf.pbrMetallicRoughness.baseColorTexture.index = addUniformTexture(m, "leaf", 255, 255, 255);
  m.images.back().image.assign(4 * 4 * 4, 255);
  for (size_t i = 3; i < m.images.back().image.size(); i += 4) m.images.back().image[i] = alpha;
  tinygltf::Material wall;
  wall.name = "wall";
  wall.pbrMetallicRoughness.metallicFactor = 0.0;
  m.materials = {leaf, wall};
  tinygltf::Scene scene;
  scene.nodes.push_back(addQuad(m, -1, 1, 0));
  scene.nodes.push_back(addQuad(m, -1, 1, 1));
  m.nodes.back().translation = {0, 0, -1};
  tinygltf::Camera cam;
  cam.type = "perspective";
  cam.perspective.yfov = 0.5;
  cam.perspective.aspectRatio = 1.0;
  cam.perspective.znear = 0.1;
  m.cameras.push_back(cam);
  tinygltf::Node cn;
  cn.camera = 0;
  cn.translation = {0, 0, 3};
  m.nodes.push_back(cn);
  scene.nodes.push_back(int(m.nodes.size() - 1));
  m.scenes.push_back(scene);
  m.defaultScene = 0;
  return m;
}

}  // namespace

TEST_CASE("an alpha-masked glTF material is foliage where its texture is opaque and lets rays through where it is not", "[import]") {
  const std::string dir = test::scratchDir("import_gltf_mask");
  const ImportResult opaque = importFile(writeScene(maskedScene(255), dir, "opaque.glb", true));
  const ImportResult clear = importFile(writeScene(maskedScene(0), dir, "clear.glb", true));
  const GBuffer& o = opaque.frames[0].gbuffer;
  const GBuffer& c = clear.frames[0].gbuffer;
  const size_t i = o.index(8, 8);
  REQUIRE(o.z[i] < kSkyThreshold);
  REQUIRE(c.z[i] < kSkyThreshold);
  CHECK(byteOf(o.gb2[i], 3) == TS_MATERIAL_FOLIAGE);
  CHECK(int(byteOf(o.gb2[i], 2)) == unorm(0.5));  // transmission parameter
  CHECK(int(byteOf(o.gb1[i], 1)) == srgbCode(0.6));
  // Alpha 0 < cutoff 0.5: the ray passes the leaf and hits the wall 1 unit further (deeper depth).
  CHECK(byteOf(c.gb2[i], 3) == TS_MATERIAL_STANDARD);
  CHECK((c.z[i] >> 8) > (o.z[i] >> 8));
}

TEST_CASE("a model without lights gets --lights N placed lights, radii 5-15% of its diagonal, near its surfaces", "[import]") {
  const std::string dir = test::scratchDir("import_placed_lights");
  const std::string path = writeScene(maskedScene(255), dir, "placed.gltf", false);
  ImportOptions o;
  o.width = 16;
  o.height = 16;
  o.num_lights = 40;
  o.seed = 7;
  ImportResult r;
  std::string err;
  REQUIRE(importScene(path, o, &r, &err));
  CHECK(r.lights_source == "placed (seed 7)");
  const std::vector<Light>& L = r.frames[0].lights.lights;
  REQUIRE(L.size() == 40);
  // Bounds: x, y in [-1, 1], z in [-1, 0]; diagonal sqrt(4 + 4 + 1) = 3.
  const double diag = 3.0;
  int points = 0, spots = 0, lines = 0;
  for (const Light& l : L) {
    CHECK(l.radius >= 0.05 * diag - 1e-9);
    CHECK(l.radius <= 0.15 * diag + 1e-9);
    // Within 8% of the diagonal of the quads (the largest offset along a surface normal).
    CHECK(std::abs(l.position.x) <= 1.0 + 0.08 * diag);
    CHECK(std::abs(l.position.y) <= 1.0 + 0.08 * diag);
    CHECK(l.position.z >= -1.0 - 0.08 * diag);
    CHECK(l.position.z <= 0.08 * diag);
    points += l.type == LightType::Point;
    spots += l.type == LightType::Spot;
    lines += l.type == LightType::Line;
  }
  CHECK(points > 0);
  CHECK(spots > 0);
  CHECK(lines > 0);
  // Another seed places them elsewhere.
  o.seed = 8;
  ImportResult r2;
  REQUIRE(importScene(path, o, &r2, &err));
  CHECK(lightsToJson(r2.frames[0].lights) != lightsToJson(r.frames[0].lights));
}
