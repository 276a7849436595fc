// tests/test_extension_tables.cpp — every row of the extension tables (features.def materials,
// light_types.def, kernel_isas.def) works end to end: a row added without the rest of
// docs/extending.md's steps fails here (or does not compile: the switches below have no default);
// and every field of subtile_record.def is documented.
#include <fstream>
#include <set>

#include <catch2/catch.hpp>

#include "overlay_runtime/frame_recording.h"
#include "overlay_runtime/kernel_resolver.h"
#include "permutations/blob_format.h"
#include "permutations/kernel_isa.h"
#include "permutations/permutation_key.h"
#include "tests/pipeline_helpers.h"

using namespace tileshade;
using namespace tileshade::pipeline;
using namespace tileshade::test;

namespace {

/// A 64x32 plane facing the camera, lit by `lights`, every pixel of material `id` with specular.
GBuffer materialPlane(uint8_t id) {
  PlaneSceneParams p;
  p.width = 64;
  p.height = 32;
  p.material.material_id = id;
  p.material.albedo = {180, 140, 100};
  p.material.specular_albedo = 90;
  p.material.smoothness = 120;
  p.material.material_param = 128;
  p.material.irradiance = {20, 20, 20};
  return makePlaneGBuffer(p);
}

/// One light of `type` in front of the plane of materialPlane() (z = 0), reaching all of it.
Light lightOfType(LightType type) {
  switch (type) {  // no default: a new row of light_types.def must say how a test makes one
    case LightType::Point: return makePointLight({0.3, 0.2, 1.0}, {1.0, 0.9, 0.8}, 2.0, 6.0);
    case LightType::Spot: return makeSpotLight({0.0, 0.0, 2.0}, {0.0, 0.0, -1.0}, 30.0, 60.0, {0.9, 1.0, 0.8}, 3.0, 8.0);
    case LightType::Line: return makeLineLight({-1.0, 0.0, 1.0}, {1.0, 0.3, 1.2}, {0.8, 0.9, 1.0}, 2.0, 6.0);
  }
  FAIL("light type " << int(type) << " has no maker in this test");
  return {};
}

/// The canonical keys the frame's subtiles were classified to (uber mode, recorded).
std::set<uint32_t> recordedKeys(const GBuffer& g, const LightList& lights) {
  FrameRecorder recorder;
  RenderOptions o;
  o.recorder = &recorder;
  std::string err;
  auto r = FrameRenderer::create(o, &err);
  REQUIRE(r);
  HdrImage img;
  FrameStats fs;
  REQUIRE(r->render(g, lights, &img, &fs, &err));
  std::set<uint32_t> keys;
  for (const SubtileRecord& s : recorder.subtiles())
    if (s.inside && s.resolution != RecordedResolution::NotShaded) keys.insert(s.key);
  return keys;
}

}  // namespace

TEST_CASE("tables: every material row of features.def is detected by its id and shades like the reference") {
  const uint32_t material_bits = featureGroupBits(FeatureGroup::Material);
  for (const FeatureInfo& f : featureTable()) {
    if (f.group != FeatureGroup::Material) continue;
    INFO("material " << f.name << " (id " << f.material_id << ")");
    REQUIRE(f.material_id >= 0);
    const GBuffer g = materialPlane(uint8_t(f.material_id));
    const LightList lights = single(lightOfType(LightType::Point));
    const std::set<uint32_t> keys = recordedKeys(g, lights);
    REQUIRE(!keys.empty());
    // Its own bit and no other material but those the canonical form implies (MatStandard, whose
    // code comes with translucent, foliage and emissive: features.def's Live column).
    for (uint32_t k : keys)
      CHECK((k & material_bits) == (canonicalize(PermutationKey{(k & ~material_bits) | (1u << f.bit)}).bits & material_bits));
    for (uint32_t k : keys) CHECK(((k >> f.bit) & 1u) == 1u);
    checkClose(renderBoth(g, lights));  // kernel and reference agree (and perm equals uber)
  }
}

TEST_CASE("tables: every light type of light_types.def round-trips through JSON, sets its feature and shades like the reference") {
  const uint32_t type_bits = featureGroupBits(FeatureGroup::LightType);
  int rows = 0;
#define TS_LIGHT_TYPE(Name, UPPER, Id, Feature_, json, Desc)                                       \
  {                                                                                                 \
    ++rows;                                                                                         \
    INFO("light type " #Name);                                                                      \
    CHECK(int(LightType::Name) == TS_LIGHT_##UPPER);                                                \
    CHECK(std::string(lightTypeName(LightType::Name)) == #json);                                    \
    const LightList lights = single(lightOfType(LightType::Name));                                  \
    LightList back;                                                                                 \
    std::string err;                                                                                \
    REQUIRE(parseLightsJson(lightsToJson(lights), "round-trip", &back, &err));                      \
    REQUIRE(back.lights.size() == 1);                                                               \
    CHECK(back.lights[0].type == LightType::Name);                                                  \
    const GBuffer g = materialPlane(0);                                                             \
    const std::set<uint32_t> keys = recordedKeys(g, lights);                                        \
    REQUIRE(!keys.empty());                                                                         \
    for (uint32_t k : keys) CHECK((k & type_bits) == (1u << unsigned(Feature::Feature_)));          \
    checkClose(renderBoth(g, lights));                                                              \
  }
#include "master_shader/light_types.def"
  CHECK(rows == TS_LIGHT_TYPES);
}

TEST_CASE("tables: every ISA row parses by name and -march, frames its blobs, and its übershader gives the same bits") {
  const Scene& scene = defaultScene(160, 96);
  std::vector<uint16_t> first;
  std::string first_isa;
  std::set<uint32_t> ids;
  for (KernelIsa isa : kernelIsasByPreference()) {
    INFO("ISA " << isaName(isa));
    CHECK(ids.insert(uint32_t(isa)).second);  // ids are unique
    KernelIsa parsed{};
    CHECK((parseIsa(isaName(isa), &parsed) && parsed == isa));
    CHECK((parseIsa(isaMarch(isa), &parsed) && parsed == isa));
    CHECK(uberKernel(isa, false) != nullptr);
    CHECK(uberKernel(isa, true) != nullptr);
    // A blob header with this ISA parses back to it (the loader's ISA check knows the row).
    const std::string code(64, char(0xC3));  // ret
    PermutationKey key;  // a canonical key
    key.set(Feature::MatStandard);
    key.set(Feature::LightPoint);
    key.set(Feature::DiffuseOnlyLights);
    const std::string blob = makeBlob(key, isa, code, 0, 7);
    BlobInfo info;
    const uint8_t* body = nullptr;
    CHECK(parseBlob(reinterpret_cast<const uint8_t*>(blob.data()), blob.size(), 1u << 20, &info, &body) == BlobError::None);
    CHECK(info.isa == isa);
    if (!cpuSupports(isa)) continue;
    RenderOptions o;
    o.isa = isa;
    o.isa_forced = true;
    const HdrImage img = renderUber(scene.gbuffer, scene.lights, o);
    if (first_isa.empty()) {
      first = img.rgba;
      first_isa = isaName(isa);
    } else {
      INFO("compared with " << first_isa);
      CHECK(img.rgba == first);
    }
  }
  uint32_t unused = 1;
  while (ids.count(unused)) ++unused;
  CHECK_FALSE(isKnownIsaId(unused));
  CHECK(cpuSupports(bestCpuIsa()));
}

TEST_CASE("every field of subtile_record.def has a line in docs/visualisation.md's table", "[record]") {
  std::ifstream in(std::string(TILESHADE_SOURCE_DIR) + "/docs/visualisation.md");
  REQUIRE(in);
  std::set<std::string> documented;  // the `name`s in the first column of the per-subtile table
  bool in_section = false;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("**Per subtile**", 0) == 0) in_section = true;
    else if (line.rfind("**Per tile**", 0) == 0) in_section = false;
    if (!in_section || line.rfind("| `", 0) != 0) continue;
    const std::string first = line.substr(0, line.find(" |", 2));
    for (size_t b = first.find('`'); b != std::string::npos; b = first.find('`', first.find('`', b + 1) + 1)) {
      const size_t e = first.find('`', b + 1);
      if (e == std::string::npos) break;
      std::string name = first.substr(b + 1, e - b - 1);
      documented.insert(name.substr(0, name.find('[')));  // lights[stage] -> lights
    }
  }
  std::vector<std::string> missing;
#define TS_SUBTILE_FIELD(Type, Name, Init, Doc) \
  if (!documented.count(#Name)) missing.push_back(#Name);
#define TS_SUBTILE_ARRAY(Type, Name, Count, Doc) TS_SUBTILE_FIELD(Type, Name, 0, Doc)
#include "tileshade/subtile_record.def"
  for (const std::string& m : missing) UNSCOPED_INFO("undocumented field: " << m);
  CHECK(missing.empty());
  CHECK(documented.count("key"));  // the parse found the table at all
}
