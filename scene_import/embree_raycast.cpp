// scene_import/embree_raycast.cpp — Embree scene, alpha-test filter, and per-pixel G-buffer encoding.
#include "scene_import/embree_raycast.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <thread>

#include <embree3/rtcore.h>

#include "master_shader/shading_constants.h"
#include "scene/ambient_sky.h"
#include "scene/camera.h"
#include "scene/worker_count.h"
#include "scene_import/surface_encoding.h"

namespace tileshade::import {

struct ModelRaycaster::Impl {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  const Model* model = nullptr;
  const std::vector<MappedMaterial>* materials = nullptr;
  const std::vector<Texture>* textures = nullptr;
  std::vector<float> texel_density;  ///< per triangle: sqrt(uv area / world area)
  double diag = 1.0;
  std::string device_error;

  const Texture* texture(int index) const {
    if (index < 0 || size_t(index) >= textures->size()) return nullptr;
    const Texture& t = (*textures)[size_t(index)];
    return t.valid() ? &t : nullptr;
  }
  ~Impl() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }
};

namespace {

void onEmbreeError(void* user, RTCError, const char* message) {
  auto* impl = static_cast<ModelRaycaster::Impl*>(user);
  if (impl->device_error.empty()) impl->device_error = message ? message : "unknown Embree error";
}

glm::dvec2 interpolateUv(const Triangle& t, double u, double v) {
  return glm::dvec2(t.uv[0]) * (1.0 - u - v) + glm::dvec2(t.uv[1]) * u + glm::dvec2(t.uv[2]) * v;
}

/// Alpha test of masked materials: texels below the cutoff let the ray through.
void alphaFilter(const RTCFilterFunctionNArguments* args) {
  const auto* impl = static_cast<const ModelRaycaster::Impl*>(args->geometryUserPtr);
  for (unsigned i = 0; i < args->N; ++i) {
    if (args->valid[i] == 0) continue;
    const unsigned prim = RTCHitN_primID(args->hit, args->N, i);
    const Triangle& t = impl->model->triangles[prim];
    const MappedMaterial& m = (*impl->materials)[size_t(t.material)];
    if (!m.alpha_test) continue;
    const Texture* tex = impl->texture(m.albedo_texture);
    if (!tex) continue;
    const glm::dvec2 uv = interpolateUv(t, RTCHitN_u(args->hit, args->N, i), RTCHitN_v(args->hit, args->N, i));
    if (tex->sample(uv, 0.0).a < m.alpha_cutoff) args->valid[i] = 0;
  }
}

}  // namespace

ModelRaycaster::ModelRaycaster() : impl_(std::make_unique<Impl>()) {}
ModelRaycaster::~ModelRaycaster() = default;

bool ModelRaycaster::build(const Model& model, const std::vector<MappedMaterial>& materials,
                           const std::vector<Texture>& textures, std::string* err) {
  Impl& I = *impl_;
  I.model = &model;
  I.materials = &materials;
  I.textures = &textures;
  I.diag = glm::length(model.bounds_hi - model.bounds_lo);
  I.device = rtcNewDevice(nullptr);
  if (!I.device) {
    *err = "Embree: cannot create a device";
    return false;
  }
  rtcSetDeviceErrorFunction(I.device, onEmbreeError, &I);
  I.scene = rtcNewScene(I.device);
  rtcSetSceneBuildQuality(I.scene, RTC_BUILD_QUALITY_HIGH);
  rtcSetSceneFlags(I.scene, RTC_SCENE_FLAG_ROBUST);
  RTCGeometry geom = rtcNewGeometry(I.device, RTC_GEOMETRY_TYPE_TRIANGLE);
  const size_t n = model.triangles.size();
  auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                        3 * sizeof(float), 3 * n));
  auto* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                             3 * sizeof(unsigned), n));
  if (!v || !idx) {
    rtcReleaseGeometry(geom);
    *err = "Embree: cannot allocate geometry buffers: " + I.device_error;
    return false;
  }
  I.texel_density.resize(n);
  bool any_alpha = false;
  for (size_t t = 0; t < n; ++t) {
    const Triangle& tri = model.triangles[t];
    for (int k = 0; k < 3; ++k) {
      for (int a = 0; a < 3; ++a) v[9 * t + 3 * size_t(k) + size_t(a)] = tri.p[k][a];
      idx[3 * t + size_t(k)] = unsigned(3 * t + size_t(k));
    }
    const double world = glm::length(glm::cross(glm::dvec3(tri.p[1] - tri.p[0]), glm::dvec3(tri.p[2] - tri.p[0])));
    const glm::dvec2 e1(tri.uv[1] - tri.uv[0]), e2(tri.uv[2] - tri.uv[0]);
    const double uv = std::fabs(e1.x * e2.y - e1.y * e2.x);
    I.texel_density[t] = world > 0 ? float(std::sqrt(uv / world)) : 0.0f;
    any_alpha |= materials[size_t(tri.material)].alpha_test;
  }
  if (any_alpha) {
    rtcSetGeometryUserData(geom, &I);
    rtcSetGeometryIntersectFilterFunction(geom, alphaFilter);
    rtcSetGeometryOccludedFilterFunction(geom, alphaFilter);
  }
  rtcCommitGeometry(geom);
  rtcAttachGeometry(I.scene, geom);
  rtcReleaseGeometry(geom);
  rtcCommitScene(I.scene);
  if (!I.device_error.empty()) {
    *err = "Embree: " + I.device_error;
    return false;
  }
  return true;
}

namespace {

/// The primary ray from the eye along d (unit), nothing hit yet.
RTCRayHit primaryRay(const glm::dvec3& eye, const glm::dvec3& d) {
  RTCRayHit rh{};
  rh.ray.org_x = float(eye.x);
  rh.ray.org_y = float(eye.y);
  rh.ray.org_z = float(eye.z);
  rh.ray.dir_x = float(d.x);
  rh.ray.dir_y = float(d.y);
  rh.ray.dir_z = float(d.z);
  rh.ray.tnear = 0.0f;
  rh.ray.tfar = INFINITY;
  rh.ray.mask = ~0u;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
  return rh;
}

/// The shading normal `ns` bent by a tangent-space normal-map sample (`tn` in [-1, 1], x and y
/// already scaled); `ns` unchanged when the triangle's UVs or the tangent are degenerate.
glm::dvec3 normalMapped(const Triangle& tri, const glm::dvec3& e1, const glm::dvec3& e2, const glm::dvec3& ns,
                        const glm::dvec3& tn) {
  const glm::dvec2 d1(tri.uv[1] - tri.uv[0]), d2(tri.uv[2] - tri.uv[0]);
  const double det = d1.x * d2.y - d1.y * d2.x;
  if (std::fabs(det) <= 1e-20) return ns;
  glm::dvec3 tg = (e1 * d2.y - e2 * d1.y) / det;
  tg -= ns * glm::dot(ns, tg);
  if (glm::dot(tg, tg) <= 1e-20) return ns;
  tg = glm::normalize(tg);
  const glm::dvec3 bt = glm::cross(ns, tg) * (det < 0 ? -1.0 : 1.0);
  const glm::dvec3 mapped = tg * tn.x + bt * tn.y + ns * tn.z;
  return glm::dot(mapped, mapped) > 1e-20 ? glm::normalize(mapped) : ns;
}

/// Whether anything lies within `reach` of `o` towards the sky direction `up` (one occlusion ray).
bool occludedTowards(RTCScene scene, RTCIntersectContext* ctx, const glm::dvec3& o, const glm::dvec3& up, double reach) {
  RTCRay occ{};
  occ.org_x = float(o.x);
  occ.org_y = float(o.y);
  occ.org_z = float(o.z);
  occ.dir_x = float(up.x);
  occ.dir_y = float(up.y);
  occ.dir_z = float(up.z);
  occ.tnear = 0.0f;
  occ.tfar = float(reach);
  occ.mask = ~0u;
  rtcOccluded1(scene, ctx, &occ);
  return occ.tfar < 0;  // Embree sets tfar = -inf on an occluded ray
}

/// One camera's per-pixel constants.
struct ViewRays {
  const ViewCamera& view;
  double aspect, tan_half, pixel_angle;
  glm::dmat3 cam_to_world;
};

/// G-buffer pixel i of the surface the primary ray `rh` (direction d) hit: normals (two-sided,
/// normal-mapped, facing the eye), textured material, sky visibility, irradiance, depth.
void shadeHit(const ModelRaycaster::Impl& I, const ViewRays& rays, RTCIntersectContext* ctx, const RTCRayHit& rh,
              const glm::dvec3& d, GBuffer& gb, size_t i) {
  const Triangle& tri = I.model->triangles[rh.hit.primID];
  const MappedMaterial& material = (*I.materials)[size_t(tri.material)];
  const double u = rh.hit.u, v = rh.hit.v, w = 1.0 - u - v;
  const double t = rh.ray.tfar;
  const glm::dvec3 p = rays.view.eye + t * d;
  const glm::dvec3 e1 = glm::dvec3(tri.p[1]) - glm::dvec3(tri.p[0]), e2 = glm::dvec3(tri.p[2]) - glm::dvec3(tri.p[0]);
  glm::dvec3 ng = glm::normalize(glm::cross(e1, e2));
  if (glm::dot(ng, d) > 0) ng = -ng;
  glm::dvec3 ns = glm::dvec3(tri.n[0]) * w + glm::dvec3(tri.n[1]) * u + glm::dvec3(tri.n[2]) * v;
  ns = glm::dot(ns, ns) > 1e-20 ? glm::normalize(ns) : ng;
  if (glm::dot(ns, ng) < 0) ns = -ns;  // two-sided: the shading normal faces the viewer's side
  const glm::dvec2 uv = interpolateUv(tri, u, v);
  // Mip level from the pixel's footprint on the surface (isotropic: the foreshortening's square root).
  const double cos_view = std::max(std::fabs(glm::dot(ng, d)), 0.05);
  const double footprint = t * rays.pixel_angle / std::sqrt(cos_view);
  // The texture's mip level: footprint x texel density x the texture's size.
  auto lodOf = [&](const Texture& tex) {
    return std::log2(std::max(footprint * I.texel_density[rh.hit.primID] *
                              std::sqrt(double(tex.width()) * tex.height()), 1e-30));
  };
  // glTF metallic-roughness and emissive textures map the material again at this pixel.
  MappedMaterial textured;
  if (material.perPixel()) {
    SurfaceSamples samples;
    if (const Texture* mr = I.texture(material.metal_rough_texture)) samples.metal_rough = mr->sample(uv, lodOf(*mr));
    if (const Texture* em = I.texture(material.emissive_texture)) samples.emissive = glm::dvec3(em->sample(uv, lodOf(*em)));
    textured = surfaceAt(material, samples);
  }
  const MappedMaterial& m = material.perPixel() ? textured : material;
  glm::dvec3 albedo = m.albedo;
  if (const Texture* tex = I.texture(m.albedo_texture)) albedo *= glm::dvec3(tex->sample(uv, lodOf(*tex)));
  if (const Texture* nt = I.texture(m.normal_texture)) {
    glm::dvec3 tn = glm::dvec3(nt->sample(uv, lodOf(*nt))) * 2.0 - 1.0;
    tn.x *= m.normal_scale;
    tn.y *= m.normal_scale;
    ns = normalMapped(tri, e1, e2, ns, tn);
  }
  // Keep shading normals facing the eye (a normal map must not turn a visible surface away).
  const double nv = glm::dot(ns, -d);
  if (nv < 0.05) ns = glm::normalize(ns + (-d) * (0.05 - nv));
  // Sky visibility: hemisphere facing up, halved-and-more under cover (one occlusion ray).
  double vis = 0.5 + 0.5 * ns.y;
  const glm::dvec3 o = p + ng * (I.diag * 1e-5);
  const glm::dvec3 up = glm::normalize(ng + glm::dvec3(0.0, 1.3, 0.0));
  if (occludedTowards(I.scene, ctx, o, up, I.diag)) vis *= 0.3;
  if (const Texture* ao = I.texture(m.occlusion_texture)) vis *= occlusionAt(ao->sample(uv, lodOf(*ao)).r, m.occlusion_strength);
  const glm::dvec3 E = ambientSky() * (0.15 + 0.85 * vis) / kImportIrradianceScale;
  const glm::dvec3 nb = ns * 0.5 + 0.5;
  gb.gb0[i] = unorm8(nb.x) | unorm8(nb.y) << 8 | unorm8(nb.z) << 16 | unorm8(m.smoothness) << 24;
  gb.gb1[i] = srgb8(albedo.r) | srgb8(albedo.g) << 8 | srgb8(albedo.b) << 16 | unorm8(m.specular) << 24;
  gb.gb2[i] = unorm8(vis) | unorm8(m.parameter) << 16 | uint32_t(m.material_id) << 24;
  gb.gb3[i] = unorm8(E.r) | unorm8(E.g) << 8 | unorm8(E.b) << 16;
  gb.z[i] = encodeDepth24(gb.camera.world_to_ndc, p) << 8 | (1u << m.material_id);
}

}  // namespace

void ModelRaycaster::castView(const ViewCamera& view, GBuffer* out) const {
  GBuffer& gb = *out;
  const double tan_half = std::tan(glm::radians(view.vertical_fov_deg) * 0.5);
  const ViewRays rays{view, double(gb.width) / double(gb.height), tan_half, 2.0 * tan_half / double(gb.height),
                      glm::transpose(glm::dmat3(gb.camera.world_to_camera))};
  auto shadeRow = [&](int y) {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    const double ny = 1.0 - 2.0 * (y + 0.5) / gb.height;
    for (int x = 0; x < gb.width; ++x) {
      const size_t i = gb.index(x, y);
      const double nx = 2.0 * (x + 0.5) / gb.width - 1.0;
      const glm::dvec3 d =
          glm::normalize(rays.cam_to_world * glm::dvec3(nx * rays.tan_half * rays.aspect, ny * rays.tan_half, -1.0));
      RTCRayHit rh = primaryRay(view.eye, d);
      rtcIntersect1(impl_->scene, &ctx, &rh);
      if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) gb.setSkyPixel(i);
      else shadeHit(*impl_, rays, &ctx, rh, d, gb, i);
    }
  };
  std::atomic<int> next{0};
  auto worker = [&] {
    for (int y = next.fetch_add(1); y < gb.height; y = next.fetch_add(1)) shadeRow(y);
  };
  const int threads = std::min(workerCount(0), std::max(1, gb.height));
  std::vector<std::thread> pool;
  for (int k = 1; k < threads; ++k) pool.emplace_back(worker);
  worker();
  for (std::thread& th : pool) th.join();
}

}  // namespace tileshade::import
