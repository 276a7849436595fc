// tests/import_test_files.h — small OBJ/MTL/glTF/PPM files the scene-import tests write, with known geometry.
#pragma once
#include <cstring>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

namespace tileshade::test {

inline void writeText(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  REQUIRE(out.good());
}

/// A binary PPM (P6) checkerboard of 1-texel squares, black and white (stb_image reads PNM).
inline void writeCheckerPpm(const std::string& path, int size) {
  std::string s = "P6\n" + std::to_string(size) + " " + std::to_string(size) + "\n255\n";
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) s.append(3, char(((x + y) & 1) ? 255 : 0));
  writeText(path, s);
}

/// An OBJ quad in the plane z = `z` covering x, y in [-h, h], facing +z, UVs 0..`uv_repeat`.
inline std::string quadObj(double z, double h, double uv_repeat, const std::string& mtllib, const std::string& material) {
  const std::string zs = std::to_string(z), hs = std::to_string(h), r = std::to_string(uv_repeat);
  std::string s;
  if (!mtllib.empty()) s += "mtllib " + mtllib + "\n";
  s += "v -" + hs + " -" + hs + " " + zs + "\nv " + hs + " -" + hs + " " + zs + "\nv " + hs + " " + hs + " " + zs +
       "\nv -" + hs + " " + hs + " " + zs + "\n";
  s += "vt 0 0\nvt " + r + " 0\nvt " + r + " " + r + "\nvt 0 " + r + "\n";
  s += "vn 0 0 1\n";
  if (!material.empty()) s += "usemtl " + material + "\n";
  s += "f 1/1/1 2/2/1 3/3/1\nf 1/1/1 3/3/1 4/4/1\n";
  return s;
}

/// Bytes of little-endian floats and uint16 indices for a glTF buffer.
struct BinWriter {
  std::string bytes;
  void f(float v) { bytes.append(reinterpret_cast<const char*>(&v), 4); }
  void u16(uint16_t v) { bytes.append(reinterpret_cast<const char*>(&v), 2); }
};

/// A glTF with one mesh: the cube [-1, 1]^3 (24 vertices with face normals, 36 uint16 indices),
/// one metallic-roughness material, and optionally a camera node at (0, 0, 5) looking down -z.
/// `index_override` >= 0 replaces index 0 (to test out-of-range indices); `nan_vertex` makes the
/// first vertex's x NaN; `bin_bytes` >= 0 truncates the buffer (file and declared length).
struct CubeGltf {
  double metallic = 1.0, roughness = 0.5;
  double base[3] = {0.8, 0.6, 0.4};
  bool camera = true;
  int index_override = -1;
  bool nan_vertex = false;
  int bin_bytes = -1;
};

inline void writeCubeGltf(const std::string& dir, const std::string& name, const CubeGltf& c) {
  BinWriter b;
  const float n[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (int f = 0; f < 6; ++f) {
    // Two tangent axes of the face, then its 4 corners in counter-clockwise order seen from outside.
    int a = 0;
    while (n[f][a] == 0) ++a;
    const int u = (a + 1) % 3, v = (a + 2) % 3;
    const float s = n[f][a];
    const float corners[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
    for (int k = 0; k < 4; ++k) {
      float p[3];
      p[a] = s;
      p[u] = corners[k][0];
      p[v] = corners[k][1] * s;
      if (f == 0 && k == 0 && c.nan_vertex) p[0] = std::numeric_limits<float>::quiet_NaN();
      b.f(p[0]);
      b.f(p[1]);
      b.f(p[2]);
    }
  }
  for (int f = 0; f < 6; ++f)
    for (int k = 0; k < 4; ++k) {
      b.f(n[f][0]);
      b.f(n[f][1]);
      b.f(n[f][2]);
    }
  for (int f = 0; f < 6; ++f) {
    const uint16_t o = uint16_t(4 * f);
    const uint16_t idx[6] = {o, uint16_t(o + 1), uint16_t(o + 2), o, uint16_t(o + 2), uint16_t(o + 3)};
    for (int k = 0; k < 6; ++k) b.u16(f == 0 && k == 0 && c.index_override >= 0 ? uint16_t(c.index_override) : idx[k]);
  }
  const int full = int(b.bytes.size());  // 288 + 288 + 72 = 648
  const int declared = c.bin_bytes >= 0 ? c.bin_bytes : full;
  writeText(dir + "/" + name + ".bin", b.bytes.substr(0, size_t(declared)));
  std::string j = R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0)";
  j += c.camera ? ",1]}]," : "]}],";
  j += R"("nodes":[{"mesh":0})";
  if (c.camera) j += R"(,{"camera":0,"translation":[0,0,5]})";
  j += "],";
  if (c.camera) j += R"("cameras":[{"type":"perspective","perspective":{"yfov":0.6,"znear":0.1,"zfar":100}}],)";
  j += R"("meshes":[{"name":"cube","primitives":[{"attributes":{"POSITION":0,"NORMAL":1},"indices":2,"material":0}]}],)";
  j += R"("materials":[{"name":"cubemat","pbrMetallicRoughness":{"baseColorFactor":[)" + std::to_string(c.base[0]) +
       "," + std::to_string(c.base[1]) + "," + std::to_string(c.base[2]) + R"(,1],"metallicFactor":)" +
       std::to_string(c.metallic) + R"(,"roughnessFactor":)" + std::to_string(c.roughness) + "}}],";
  j += R"("buffers":[{"uri":")" + name + R"(.bin","byteLength":)" + std::to_string(declared) + "}],";
  j += R"("bufferViews":[{"buffer":0,"byteOffset":0,"byteLength":576},{"buffer":0,"byteOffset":576,"byteLength":72}],)";
  j += R"("accessors":[{"bufferView":0,"byteOffset":0,"componentType":5126,"count":24,"type":"VEC3","min":[-1,-1,-1],"max":[1,1,1]},)";
  j += R"({"bufferView":0,"byteOffset":288,"componentType":5126,"count":24,"type":"VEC3"},)";
  j += R"({"bufferView":1,"byteOffset":0,"componentType":5123,"count":36,"type":"SCALAR"}]})";
  writeText(dir + "/" + name + ".gltf", j);
}

}  // namespace tileshade::test
