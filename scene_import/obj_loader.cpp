// scene_import/obj_loader.cpp — tinyobjloader's shapes and materials become a Model.
#include "scene_import/obj_loader.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>

#include <tiny_obj_loader.h>

namespace tileshade::import {

namespace fs = std::filesystem;

namespace {

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return s;
}

int addTexture(Model* m, const std::string& dir, const std::string& name, bool srgb, const std::string& material) {
  if (name.empty()) return -1;
  const std::string resolved = resolveTexturePath(dir, name);
  if (resolved.empty()) {
    m->warnings.push_back(m->path + ": material '" + material + "': texture '" + name +
                          "' not found; using the material colour");
    return -1;
  }
  for (size_t i = 0; i < m->textures.size(); ++i)
    if (m->textures[i].path == resolved && m->textures[i].srgb == srgb) return int(i);
  ModelTexture t;
  t.path = resolved;
  t.srgb = srgb;
  m->textures.push_back(t);
  return int(m->textures.size() - 1);
}

ModelMaterial fromMtl(const tinyobj::material_t& mt, const std::string& dir, Model* m) {
  ModelMaterial mm;
  mm.name = mt.name;
  mm.source = ModelMaterial::Source::Mtl;
  mm.base_color = glm::dvec3(mt.diffuse[0], mt.diffuse[1], mt.diffuse[2]);
  mm.specular_color = glm::dvec3(mt.specular[0], mt.specular[1], mt.specular[2]);
  mm.shininess = mt.shininess;
  mm.emissive = glm::dvec3(mt.emission[0], mt.emission[1], mt.emission[2]);
  mm.alpha = mt.dissolve;
  if (!mt.alpha_texname.empty() || mt.dissolve < 1.0) mm.alpha_mode = AlphaMode::Mask;
  mm.base_texture = addTexture(m, dir, mt.diffuse_texname, true, mt.name);
  return mm;
}

/// tinyobjloader reads a coordinate it cannot parse ("nan", "inf", "1e999") as 0 without a word; find
/// such vertex lines first so they are refused, not silently moved to the origin.
bool findNonFiniteVertex(const std::string& path, std::string* err) {
  std::ifstream in(path);
  std::string line;
  for (size_t number = 1; std::getline(in, line); ++number) {
    if (line.size() < 2 || line[0] != 'v' || (line[1] != ' ' && line[1] != '\t')) continue;
    const char* p = line.c_str() + 2;
    for (int k = 0; k < 3; ++k) {
      char* end = nullptr;
      const double d = std::strtod(p, &end);
      if (end == p) break;  // fewer than three numbers: tinyobjloader's business
      if (!std::isfinite(d)) {
        *err = path + ": line " + std::to_string(number) + ": vertex coordinate is not finite: " + line.substr(0, 80);
        return true;
      }
      p = end;
    }
  }
  return false;
}

}  // namespace

std::string resolveTexturePath(const std::string& dir, const std::string& name) {
  std::string n = name;
  std::replace(n.begin(), n.end(), '\\', '/');
  std::error_code ec;
  for (const fs::path& base : {fs::path(dir), fs::path(dir) / "textures"}) {
    const fs::path exact = base / n;
    if (fs::is_regular_file(exact, ec)) return exact.string();
    const std::string want = lower(fs::path(n).filename().string());
    std::vector<std::string> matches;
    for (fs::directory_iterator it(base, ec), end; !ec && it != end; it.increment(ec))
      if (lower(it->path().filename().string()) == want && it->is_regular_file(ec)) matches.push_back(it->path().string());
    std::sort(matches.begin(), matches.end());  // deterministic when case variants coexist
    if (!matches.empty()) return matches.front();
  }
  return "";
}

namespace {

/// tinyobjloader's parse of `path` (triangulated, MTL files searched beside it); its warning kept.
bool parseObj(const std::string& path, const std::string& dir, tinyobj::ObjReader* reader, Model* out,
              std::string* err) {
  tinyobj::ObjReaderConfig config;
  config.triangulate = true;
  config.vertex_color = false;
  config.mtl_search_path = dir;
  if (findNonFiniteVertex(path, err)) return false;
  if (!reader->ParseFromFile(path, config)) {
    std::string e = reader->Error();
    while (!e.empty() && (e.back() == '\n' || e.back() == '\r')) e.pop_back();
    *err = path + ": not a valid OBJ file: " + (e.empty() ? "parse failed" : e);
    return false;
  }
  if (!reader->Warning().empty()) {
    std::string w = reader->Warning();
    while (!w.empty() && w.back() == '\n') w.pop_back();
    out->warnings.push_back(path + ": " + w.substr(0, 300));
  }
  return true;
}

/// The OBJ's materials (without an mtllib: "<stem>.mtl" beside it, when present) into out.
bool loadMaterials(const std::string& path, const std::string& dir, const tinyobj::ObjReader& reader, Model* out,
                   std::string* err) {
  std::vector<tinyobj::material_t> materials = reader.GetMaterials();
  if (materials.empty()) {  // no mtllib: try "<stem>.mtl" beside the OBJ
    const fs::path sibling = fs::path(path).replace_extension(".mtl");
    std::ifstream in(sibling);
    if (in) {
      std::map<std::string, int> names;
      std::string w, e;
      tinyobj::LoadMtl(&names, &materials, &in, &w, &e);
      if (!e.empty()) {
        *err = sibling.string() + ": not a valid MTL file: " + e;
        return false;
      }
    }
  }
  for (const tinyobj::material_t& mt : materials) out->materials.push_back(fromMtl(mt, dir, out));
  return true;
}

/// "<path>: shape '<name>': face <f>", the start of a message about one face.
std::string faceName(const std::string& path, const tinyobj::shape_t& shape, size_t f) {
  return path + ": shape '" + shape.name + "': face " + std::to_string(f);
}

/// Corner k of face f from its indices, each checked against the attribute counts; missing
/// normals and texture coordinates are zero.
bool readCorner(const tinyobj::attrib_t& a, const tinyobj::index_t& idx, const std::string& path,
                const tinyobj::shape_t& shape, size_t f, int k, Triangle* tri, std::string* err) {
  auto where = [&] { return faceName(path, shape, f); };
  const size_t nv = a.vertices.size() / 3, nn = a.normals.size() / 3, nt = a.texcoords.size() / 2;
  if (idx.vertex_index < 0 || size_t(idx.vertex_index) >= nv) {
    *err = where() + ": vertex index " + std::to_string(idx.vertex_index + 1) + " out of range (" + std::to_string(nv) +
           " vertices)";
    return false;
  }
  if (idx.normal_index >= 0 && size_t(idx.normal_index) >= nn) {
    *err = where() + ": normal index " + std::to_string(idx.normal_index + 1) + " out of range (" + std::to_string(nn) +
           " normals)";
    return false;
  }
  if (idx.texcoord_index >= 0 && size_t(idx.texcoord_index) >= nt) {
    *err = where() + ": texture coordinate index " + std::to_string(idx.texcoord_index + 1) + " out of range (" +
           std::to_string(nt) + " coordinates)";
    return false;
  }
  const size_t v = size_t(idx.vertex_index);
  tri->p[k] = glm::vec3(a.vertices[3 * v], a.vertices[3 * v + 1], a.vertices[3 * v + 2]);
  if (idx.normal_index >= 0) {
    const size_t n = size_t(idx.normal_index);
    tri->n[k] = glm::vec3(a.normals[3 * n], a.normals[3 * n + 1], a.normals[3 * n + 2]);
  } else {
    tri->n[k] = glm::vec3(0.0f);
  }
  if (idx.texcoord_index >= 0) {
    const size_t t = size_t(idx.texcoord_index);
    // OBJ's v runs up from the image's bottom row; textures store the top row first (as glTF).
    tri->uv[k] = glm::vec2(a.texcoords[2 * t], 1.0f - a.texcoords[2 * t + 1]);
  } else {
    tri->uv[k] = glm::vec2(0.0f);
  }
  return true;
}

}  // namespace

bool loadObj(const std::string& path, Model* out, std::string* err) {
  const std::string dir = fs::path(path).parent_path().string();
  tinyobj::ObjReader reader;
  if (!parseObj(path, dir, &reader, out, err) || !loadMaterials(path, dir, reader, out, err)) return false;
  const tinyobj::attrib_t& a = reader.GetAttrib();
  const int default_material = int(out->materials.size());
  bool used_default = false;
  for (const tinyobj::shape_t& shape : reader.GetShapes()) {
    const int group = int(out->material_groups.size());
    out->material_groups.push_back(shape.name);
    const auto& mesh = shape.mesh;
    size_t offset = 0;
    for (size_t f = 0; f < mesh.num_face_vertices.size(); ++f) {
      const size_t count = mesh.num_face_vertices[f];
      if (count != 3 || offset + 3 > mesh.indices.size()) {
        *err = faceName(path, shape, f) + " has " + std::to_string(count) + " corners after triangulation";
        return false;
      }
      Triangle tri;
      for (int k = 0; k < 3; ++k)
        if (!readCorner(a, mesh.indices[offset + size_t(k)], path, shape, f, k, &tri, err)) return false;
      const int mid = f < mesh.material_ids.size() ? mesh.material_ids[f] : -1;
      if (mid >= int(out->materials.size())) {
        *err = faceName(path, shape, f) + ": material index out of range";
        return false;
      }
      tri.material = mid >= 0 ? mid : default_material;
      used_default |= mid < 0;
      out->triangles.push_back(tri);
      out->triangle_group.push_back(group);
      offset += 3;
    }
  }
  if (used_default) {
    ModelMaterial m;
    m.name = "(default)";
    out->materials.push_back(m);
  }
  return true;
}

}  // namespace tileshade::import
