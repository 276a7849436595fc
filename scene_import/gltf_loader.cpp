// scene_import/gltf_loader.cpp — tinygltf's node tree, accessors, materials, camera and lights become a Model.
#include "scene_import/gltf_loader.h"

#include <cmath>
#include <cstring>
#include <filesystem>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <tiny_gltf.h>

namespace tileshade::import {

namespace {

constexpr int kMaxNodeDepth = 64;

struct Ctx {
  const tinygltf::Model& g;
  Model* out;
  std::string* err;
  const std::string& path;
  bool camera_found = false;
};

bool fail(Ctx& c, const std::string& what) {
  *c.err = c.path + ": " + what;
  return false;
}

/// Reads element `i` of an accessor as up to 4 doubles, with every offset checked against the buffer.
class AccessorReader {
 public:
  bool open(Ctx& c, int index, const std::string& what, std::vector<int> allowed_types) {
    const auto& g = c.g;
    if (index < 0 || size_t(index) >= g.accessors.size()) return fail(c, what + ": accessor " + std::to_string(index) + " out of range");
    acc_ = &g.accessors[size_t(index)];
    if (acc_->sparse.isSparse) return fail(c, what + ": sparse accessors are not supported");
    bool type_ok = false;
    for (int t : allowed_types) type_ok |= acc_->type == t;
    if (!type_ok) return fail(c, what + ": accessor " + std::to_string(index) + " has the wrong element type");
    comps_ = tinygltf::GetNumComponentsInType(uint32_t(acc_->type));
    csize_ = tinygltf::GetComponentSizeInBytes(uint32_t(acc_->componentType));
    if (comps_ <= 0 || comps_ > 4 || csize_ <= 0) return fail(c, what + ": accessor " + std::to_string(index) + " has an unsupported component type");
    if (acc_->bufferView < 0 || size_t(acc_->bufferView) >= g.bufferViews.size())
      return fail(c, what + ": accessor " + std::to_string(index) + ": bufferView out of range");
    const tinygltf::BufferView& view = g.bufferViews[size_t(acc_->bufferView)];
    if (view.buffer < 0 || size_t(view.buffer) >= g.buffers.size()) return fail(c, what + ": bufferView buffer out of range");
    const std::vector<unsigned char>& buf = g.buffers[size_t(view.buffer)].data;
    const int stride = acc_->ByteStride(view);
    if (stride <= 0) return fail(c, what + ": accessor " + std::to_string(index) + ": invalid byte stride");
    stride_ = size_t(stride);
    const size_t elem = size_t(comps_) * size_t(csize_);
    const size_t begin = view.byteOffset + acc_->byteOffset;
    count_ = acc_->count;
    if (count_ > 0) {
      const size_t need = begin + (count_ - 1) * stride_ + elem;
      if (view.byteOffset + view.byteLength > buf.size() || need > view.byteOffset + view.byteLength || need < begin)
        return fail(c, what + ": accessor " + std::to_string(index) + " reads past the end of its buffer (truncated data?)");
    }
    base_ = buf.data() + begin;
    return true;
  }
  size_t count() const { return count_; }
  glm::dvec4 get(size_t i) const {
    glm::dvec4 v(0.0);
    const unsigned char* p = base_ + i * stride_;
    for (int k = 0; k < comps_; ++k) v[k] = component(p + size_t(k) * size_t(csize_));
    return v;
  }
  uint64_t index(size_t i) const { return uint64_t(get(i).x); }

 private:
  double component(const unsigned char* p) const {
    const bool norm = acc_->normalized;
    switch (acc_->componentType) {
      case TINYGLTF_COMPONENT_TYPE_FLOAT: { float f; std::memcpy(&f, p, 4); return f; }
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return norm ? p[0] / 255.0 : p[0];
      case TINYGLTF_COMPONENT_TYPE_BYTE: { int8_t b; std::memcpy(&b, p, 1); return norm ? std::max(b / 127.0, -1.0) : b; }
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: { uint16_t s; std::memcpy(&s, p, 2); return norm ? s / 65535.0 : s; }
      case TINYGLTF_COMPONENT_TYPE_SHORT: { int16_t s; std::memcpy(&s, p, 2); return norm ? std::max(s / 32767.0, -1.0) : s; }
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: { uint32_t u; std::memcpy(&u, p, 4); return u; }
      default: return 0.0;
    }
  }
  const tinygltf::Accessor* acc_ = nullptr;
  const unsigned char* base_ = nullptr;
  size_t stride_ = 0, count_ = 0;
  int comps_ = 0, csize_ = 0;
};

glm::dmat4 localMatrix(const tinygltf::Node& n) {
  if (n.matrix.size() == 16) return glm::make_mat4(n.matrix.data());
  glm::dmat4 m(1.0);
  if (n.translation.size() == 3) m = glm::translate(m, glm::dvec3(n.translation[0], n.translation[1], n.translation[2]));
  if (n.rotation.size() == 4) m *= glm::mat4_cast(glm::dquat(n.rotation[3], n.rotation[0], n.rotation[1], n.rotation[2]));
  if (n.scale.size() == 3) m = glm::scale(m, glm::dvec3(n.scale[0], n.scale[1], n.scale[2]));
  return m;
}

bool addPrimitive(Ctx& c, const tinygltf::Primitive& prim, const glm::dmat4& world, const std::string& mesh_name) {
  const std::string what = "mesh '" + mesh_name + "'";
  const int mode = prim.mode < 0 ? TINYGLTF_MODE_TRIANGLES : prim.mode;
  if (mode != TINYGLTF_MODE_TRIANGLES) {
    c.out->warnings.push_back(c.path + ": " + what + ": skipped a primitive of mode " + std::to_string(mode) + " (only triangles)");
    return true;
  }
  auto pos_it = prim.attributes.find("POSITION");
  if (pos_it == prim.attributes.end()) return fail(c, what + ": primitive without POSITION");
  AccessorReader pos, nrm, uv, idx;
  if (!pos.open(c, pos_it->second, what + " POSITION", {TINYGLTF_TYPE_VEC3})) return false;
  bool has_n = false, has_uv = false, has_idx = false;
  if (auto it = prim.attributes.find("NORMAL"); it != prim.attributes.end()) {
    if (!nrm.open(c, it->second, what + " NORMAL", {TINYGLTF_TYPE_VEC3})) return false;
    if (nrm.count() != pos.count()) return fail(c, what + ": NORMAL count differs from POSITION count");
    has_n = true;
  }
  if (auto it = prim.attributes.find("TEXCOORD_0"); it != prim.attributes.end()) {
    if (!uv.open(c, it->second, what + " TEXCOORD_0", {TINYGLTF_TYPE_VEC2})) return false;
    if (uv.count() != pos.count()) return fail(c, what + ": TEXCOORD_0 count differs from POSITION count");
    has_uv = true;
  }
  if (prim.indices >= 0) {
    if (!idx.open(c, prim.indices, what + " indices", {TINYGLTF_TYPE_SCALAR})) return false;
    has_idx = true;
  }
  const size_t corners = has_idx ? idx.count() : pos.count();
  if (corners % 3 != 0) return fail(c, what + ": " + std::to_string(corners) + " corners is not a multiple of 3");
  int material = prim.material;
  if (material >= int(c.g.materials.size())) return fail(c, what + ": material " + std::to_string(material) + " out of range");
  if (material < 0) material = int(c.g.materials.size());  // the default material, appended later
  const glm::dmat3 normal_m = glm::transpose(glm::inverse(glm::dmat3(world)));
  for (size_t t = 0; t < corners / 3; ++t) {
    Triangle tri;
    for (int k = 0; k < 3; ++k) {
      const uint64_t v = has_idx ? idx.index(3 * t + size_t(k)) : 3 * t + size_t(k);
      if (v >= pos.count())
        return fail(c, what + ": index " + std::to_string(v) + " out of range (" + std::to_string(pos.count()) + " vertices)");
      tri.p[k] = glm::vec3(world * glm::dvec4(glm::dvec3(pos.get(size_t(v))), 1.0));
      tri.n[k] = has_n ? glm::vec3(normal_m * glm::dvec3(nrm.get(size_t(v)))) : glm::vec3(0.0f);
      tri.uv[k] = has_uv ? glm::vec2(glm::dvec2(uv.get(size_t(v)))) : glm::vec2(0.0f);
    }
    tri.material = material;
    c.out->triangles.push_back(tri);
  }
  return true;
}

void addCamera(Ctx& c, const tinygltf::Camera& cam, const glm::dmat4& world) {
  if (c.camera_found || cam.type != "perspective") return;
  c.camera_found = true;
  ModelCamera mc;
  mc.eye = glm::dvec3(world[3]);
  mc.target = mc.eye + glm::normalize(glm::dvec3(world * glm::dvec4(0, 0, -1, 0)));
  mc.up = glm::normalize(glm::dvec3(world * glm::dvec4(0, 1, 0, 0)));
  mc.vertical_fov_deg = glm::degrees(cam.perspective.yfov);
  mc.z_near = cam.perspective.znear;
  mc.z_far = cam.perspective.zfar;
  c.out->camera = mc;
}

void addLight(Ctx& c, const tinygltf::Node& node, const glm::dmat4& world) {
  auto it = node.extensions.find("KHR_lights_punctual");
  if (it == node.extensions.end() || !it->second.Has("light")) return;
  const tinygltf::Value& v = it->second.Get("light");
  if (!v.IsNumber()) return;
  const int li = v.GetNumberAsInt();
  if (li < 0 || size_t(li) >= c.g.lights.size()) {
    c.out->warnings.push_back(c.path + ": node '" + node.name + "': light index out of range; skipped");
    return;
  }
  const tinygltf::Light& gl = c.g.lights[size_t(li)];
  Light l;
  if (gl.type == "point") l.type = LightType::Point;
  else if (gl.type == "spot") l.type = LightType::Spot;
  else {
    c.out->warnings.push_back(c.path + ": light '" + gl.name + "': type '" + gl.type + "' has no tileshade equivalent; skipped");
    return;
  }
  l.position = glm::dvec3(world[3]);
  l.direction = glm::normalize(glm::dvec3(world * glm::dvec4(0, 0, -1, 0)));
  if (gl.color.size() == 3) l.color = glm::dvec3(gl.color[0], gl.color[1], gl.color[2]);
  // glTF intensity is candela (point, spot); tileshade's is the numerator of 1/d^2: the same unit.
  l.intensity = gl.intensity;
  // range 0 = infinite: use the distance where the light falls to 1/1000 of its value at 1 unit.
  l.radius = gl.range > 0 ? gl.range : std::sqrt(std::max(gl.intensity, 0.0) * 1000.0);
  if (l.type == LightType::Spot) {
    l.inner_angle_deg = glm::degrees(gl.spot.innerConeAngle);
    l.outer_angle_deg = glm::degrees(gl.spot.outerConeAngle);
  }
  c.out->lights.push_back(l);
}

bool visit(Ctx& c, int node_index, const glm::dmat4& parent, int depth) {
  if (node_index < 0 || size_t(node_index) >= c.g.nodes.size()) return fail(c, "node " + std::to_string(node_index) + " out of range");
  if (depth > kMaxNodeDepth) return fail(c, "node tree deeper than 64 levels (a cycle?)");
  const tinygltf::Node& node = c.g.nodes[size_t(node_index)];
  const glm::dmat4 world = parent * localMatrix(node);
  if (node.mesh >= 0) {
    if (size_t(node.mesh) >= c.g.meshes.size()) return fail(c, "node " + std::to_string(node_index) + ": mesh out of range");
    const tinygltf::Mesh& mesh = c.g.meshes[size_t(node.mesh)];
    for (const tinygltf::Primitive& p : mesh.primitives)
      if (!addPrimitive(c, p, world, mesh.name)) return false;
  }
  if (node.camera >= 0 && size_t(node.camera) < c.g.cameras.size()) addCamera(c, c.g.cameras[size_t(node.camera)], world);
  addLight(c, node, world);
  for (int child : node.children)
    if (!visit(c, child, world, depth + 1)) return false;
  return true;
}

int imageTexture(Ctx& c, int texture_index, bool srgb) {
  if (texture_index < 0) return -1;
  const auto& g = c.g;
  if (size_t(texture_index) >= g.textures.size()) {
    c.out->warnings.push_back(c.path + ": texture " + std::to_string(texture_index) + " out of range; using the material colour");
    return -1;
  }
  const int source = g.textures[size_t(texture_index)].source;
  if (source < 0 || size_t(source) >= g.images.size()) {
    c.out->warnings.push_back(c.path + ": texture " + std::to_string(texture_index) + " has no image; using the material colour");
    return -1;
  }
  const tinygltf::Image& img = g.images[size_t(source)];
  if (img.image.empty() || img.bits != 8 || img.component != 4 ||
      img.image.size() != size_t(img.width) * size_t(img.height) * 4) {
    c.out->warnings.push_back(c.path + ": image '" + (img.uri.empty() ? img.name : img.uri) +
                              "' could not be decoded as 8-bit RGBA; using the material colour");
    return -1;
  }
  for (size_t i = 0; i < c.out->textures.size(); ++i)
    if (c.out->textures[i].gltf_image == source && c.out->textures[i].srgb == srgb) return int(i);
  ModelTexture t;
  t.gltf_image = source;
  t.srgb = srgb;
  t.width = img.width;
  t.height = img.height;
  t.channels = 4;
  t.pixels = img.image;
  c.out->textures.push_back(std::move(t));
  return int(c.out->textures.size() - 1);
}

ModelMaterial material(Ctx& c, const tinygltf::Material& m) {
  ModelMaterial mm;
  mm.name = m.name;
  mm.source = ModelMaterial::Source::Gltf;
  const auto& pbr = m.pbrMetallicRoughness;
  if (pbr.baseColorFactor.size() == 4) {
    mm.base_color = glm::dvec3(pbr.baseColorFactor[0], pbr.baseColorFactor[1], pbr.baseColorFactor[2]);
    mm.alpha = pbr.baseColorFactor[3];
  }
  mm.metallic = pbr.metallicFactor;
  mm.roughness = pbr.roughnessFactor;
  mm.base_texture = imageTexture(c, pbr.baseColorTexture.index, true);
  mm.normal_texture = imageTexture(c, m.normalTexture.index, false);
  mm.normal_scale = m.normalTexture.scale;
  mm.metal_rough_texture = imageTexture(c, pbr.metallicRoughnessTexture.index, false);
  mm.occlusion_texture = imageTexture(c, m.occlusionTexture.index, false);
  mm.occlusion_strength = m.occlusionTexture.strength;
  mm.emissive_texture = imageTexture(c, m.emissiveTexture.index, true);
  double strength = 1.0;
  if (auto it = m.extensions.find("KHR_materials_emissive_strength"); it != m.extensions.end() &&
      it->second.Has("emissiveStrength") && it->second.Get("emissiveStrength").IsNumber())
    strength = it->second.Get("emissiveStrength").GetNumberAsDouble();
  if (m.emissiveFactor.size() == 3)
    mm.emissive = glm::dvec3(m.emissiveFactor[0], m.emissiveFactor[1], m.emissiveFactor[2]) * strength;
  mm.alpha_mode = m.alphaMode == "MASK" ? AlphaMode::Mask : (m.alphaMode == "BLEND" ? AlphaMode::Blend : AlphaMode::Opaque);
  mm.alpha_cutoff = m.alphaCutoff;
  return mm;
}

}  // namespace

bool loadGltf(const std::string& path, Model* out, std::string* err) {
  tinygltf::TinyGLTF loader;
  tinygltf::Model g;
  std::string e, w;
  const bool binary = std::filesystem::path(path).extension() == ".glb" || std::filesystem::path(path).extension() == ".GLB";
  const bool ok = binary ? loader.LoadBinaryFromFile(&g, &e, &w, path) : loader.LoadASCIIFromFile(&g, &e, &w, path);
  auto trim = [](std::string s) {
    while (!s.empty() && (s.back() == '\n' || s.back() == '\r')) s.pop_back();
    for (char& ch : s) if (ch == '\n') ch = ' ';
    return s.substr(0, 400);
  };
  if (!ok) {
    *err = path + ": not a valid glTF file: " + (e.empty() ? "parse failed" : trim(e));
    return false;
  }
  if (!w.empty()) out->warnings.push_back(path + ": " + trim(w));
  Ctx c{g, out, err, path};
  for (const tinygltf::Material& m : g.materials) out->materials.push_back(material(c, m));
  std::vector<int> roots;
  if (!g.scenes.empty()) {
    const size_t s = g.defaultScene >= 0 && size_t(g.defaultScene) < g.scenes.size() ? size_t(g.defaultScene) : 0;
    roots = g.scenes[s].nodes;
  } else {
    for (size_t i = 0; i < g.nodes.size(); ++i) roots.push_back(int(i));
  }
  for (int r : roots)
    if (!visit(c, r, glm::dmat4(1.0), 0)) return false;
  bool uses_default = false;
  for (const Triangle& t : out->triangles) uses_default |= t.material == int(g.materials.size());
  if (uses_default) {
    ModelMaterial m;
    m.name = "(default)";
    out->materials.push_back(m);
  }
  return true;
}

}  // namespace tileshade::import
