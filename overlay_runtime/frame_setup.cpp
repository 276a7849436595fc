// overlay_runtime/frame_setup.cpp — kernel constants, unpack tables and the frame's float lights.
#include "overlay_runtime/frame_setup.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "master_shader/shading_constants.h"
#include "overlay_runtime/cull_volume.h"

namespace tileshade {

ts_FrameConstants makeFrameConstants(const CameraRelative& camera, int width, int height,
                                     double irradiance_scale) {
  const glm::dmat4& m = camera.ndc_to_relative;  // m[col][row]
  ts_FrameConstants c{};
  // Depth origin: the z_ndc where row W's z and constant terms cancel. Measuring depth from there
  // keeps row W accurate near the far plane, where it is a small difference of large terms.
  const double z0 = m[2][3] != 0.0 ? -m[3][3] / m[2][3] : 0.0;
  const double d0 = z0 * kDepth24Scale;
  const float d0_hi = float(d0);
  c.depth_origin_hi = d0_hi;
  c.depth_origin_lo = float(d0 - double(d0_hi));
  for (int r = 0; r < 4; ++r) {
    c.cx[r] = float(m[0][r]);
    c.cy[r] = float(m[1][r]);
    c.cd[r] = float(m[2][r] / kDepth24Scale);
    c.c0[r] = float(m[3][r] + m[2][r] * z0);
  }
  c.c0[3] = 0.0f;  // exactly zero by construction of z0 (up to double rounding)
  if (m[2][3] == 0.0) c.c0[3] = float(m[3][3]);
  c.ndc_scale[0] = float(2.0 / width);
  c.ndc_scale[1] = float(2.0 / height);
  c.irradiance_scale = float(irradiance_scale);
  return c;
}

void makeTileOrigin(const CameraRelative& camera, int width, int height, double ref_x, double ref_y,
                    uint32_t ref_depth, ts_TileOrigin* out, glm::dvec3* origin_d) {
  const glm::dmat4& m = camera.ndc_to_relative;  // m[col][row]
  const double s0 = 2.0 / width, s1 = 2.0 / height;
  const glm::dvec4 ndc(ref_x * s0 - 1.0, 1.0 - ref_y * s1, double(ref_depth) / kDepth24Scale, 1.0);
  const glm::dvec4 h = m * ndc;
  const glm::dvec3 o = glm::dvec3(h) / h.w;
  *origin_d = o;
  ts_TileOrigin t{};
  for (int r = 0; r < 3; ++r) {
    t.origin[r] = float(o[r]);
    // N_r = row_r - O_r row_W: linear in (x_ndc, y_ndc, z_ndc) and zero at the reference point.
    t.dx[r] = float((m[0][r] - o[r] * m[0][3]) * s0);
    t.dy[r] = float(-(m[1][r] - o[r] * m[1][3]) * s1);
    t.dd[r] = float((m[2][r] - o[r] * m[2][3]) / kDepth24Scale);
  }
  t.ref_x = float(ref_x);
  t.ref_y = float(ref_y);
  t.ref_depth = float(ref_depth);
  *out = t;
}

void lightForTile(const FrameLight& f, const glm::dvec3& origin, ts_Light* k, float (*planes)[4]) {
  *k = f.kernel;
  const glm::dvec3 pos = f.position_d - origin;
  for (int j = 0; j < 3; ++j) k->pos[j] = float(pos[j]);
  for (int p = 0; p < f.num_planes; ++p) {
    const glm::vec4& pl = f.planes[size_t(p)];
    const double d = f.plane_offset_d[size_t(p)] + glm::dot(glm::dvec3(glm::vec3(pl)), origin);
    planes[p][0] = pl.x;
    planes[p][1] = pl.y;
    planes[p][2] = pl.z;
    planes[p][3] = float(std::clamp(d, -1e30, 1e30));
  }
}

ts_UnpackTables makeUnpackTables() {
  // 512 pow/exp2 in double: made once per process, not once per frame.
  static const ts_UnpackTables tables = [] {
    ts_UnpackTables t{};
    for (int b = 0; b < 256; ++b) {
      const double c = b / 255.0;
      t.srgb[b] = float(c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4));
      t.spec_power[b] = float(std::exp2(TS_SPEC_POWER_MIN_LOG2 + TS_SPEC_POWER_RANGE_LOG2 * c));
    }
    return t;
  }();
  return tables;
}

static glm::vec3 toFloat(const glm::dvec3& v) { return glm::vec3(v); }

// The camera-relative box holding every point the frame can shade (the view frustum's corners).
struct ViewBox {
  glm::dvec3 lo{0.0}, hi{0.0};
};

static ViewBox viewBox(const CameraRelative& cam, int width, int height) {
  ViewBox b{glm::dvec3(INFINITY), glm::dvec3(-INFINITY)};
  for (int i = 0; i < 8; ++i) {
    const glm::dvec4 ndc((i & 1) ? 1.0 : -1.0, (i & 2) ? 1.0 : -1.0, (i & 4) ? double(kMaxGeometryDepth24) / kDepth24Scale : 0.0, 1.0);
    const glm::dvec4 h = cam.ndc_to_relative * ndc;
    const glm::dvec3 p = glm::dvec3(h) / h.w;
    b.lo = glm::min(b.lo, p);
    b.hi = glm::max(b.hi, p);
  }
  (void)width;
  (void)height;
  return b;
}

// Clips segment [a, b] to the box grown by `grow` (slab method, double). For every shaded point
// that the light can reach, the closest point of the whole segment lies inside the grown box, so
// the closest point of the clipped segment is the same point: shading is unchanged, but a very
// long line (say 2e9 units) keeps float precision in the kernel. Returns false if no overlap.
static bool clipSegment(glm::dvec3* a, glm::dvec3* b, const ViewBox& box, double grow) {
  double t0 = 0.0, t1 = 1.0;
  const glm::dvec3 d = *b - *a;
  for (int k = 0; k < 3; ++k) {
    const double lo = box.lo[k] - grow, hi = box.hi[k] + grow;
    if (d[k] == 0.0) {
      if ((*a)[k] < lo || (*a)[k] > hi) return false;
      continue;
    }
    double u0 = (lo - (*a)[k]) / d[k], u1 = (hi - (*a)[k]) / d[k];
    if (u0 > u1) std::swap(u0, u1);
    t0 = std::max(t0, u0);
    t1 = std::min(t1, u1);
  }
  if (!(t0 <= t1)) return false;
  const glm::dvec3 a0 = *a;
  *a = a0 + d * t0;
  *b = a0 + d * t1;
  return true;
}

enum class Conversion { Ok, ZeroRadius, OutsideView };

// Converts one file light into *out (a default-constructed FrameLight, written in place); fails
// when it can never contribute (R = 0, or a line light that cannot reach the view volume), leaving
// *out to be discarded.
static Conversion convertLight(const Light& in, uint32_t index, const glm::dvec3& cam, const ViewBox& view,
                               double attenuation_cutoff, FrameLight* out) {
  if (!(in.radius > 0.0)) return Conversion::ZeroRadius;
  FrameLight& f = *out;
  f.file_index = index;
  f.type = uint8_t(in.type);  // LightType and TS_LIGHT_* are the same rows of light_types.def
  ts_Light& k = f.kernel;
  const double R = attenuationCutoffRadius(in.radius, attenuation_cutoff);
  k.threshold = float(-1.0 / (TS_ATT_BIAS + R * R));
  // Beyond d2 = R^2 + 1e-5 (0.01 + R^2), 1 / (0.01 + d2) is below -threshold by 1e-5 relative,
  // far more than float rounding of the kernel's attenuation: att is exactly 0 there.
  k.cull_dist2 = std::nextafter(float(R * R + 1e-5 * (TS_ATT_BIAS + R * R)), INFINITY);
  for (int c = 0; c < 3; ++c)
    k.color[c] = float(std::clamp(in.color[c] * in.intensity, 0.0, TS_MAX_LIGHT_RADIANCE));
  glm::dvec3 p = in.position - cam;
  glm::dvec3 line_end = in.end - cam;
  if (in.type == LightType::Line && !clipSegment(&p, &line_end, view, R * 1.001 + 1e-3 * (1.0 + glm::length(view.hi - view.lo))))
    return Conversion::OutsideView;
  for (int c = 0; c < 3; ++c) k.pos[c] = float(p[c]);
  f.position_d = p;
  f.diffuse_only = in.diffuse_only;
  f.stencil_mask = in.stencil_mask;
  f.num_planes = in.num_clip_planes;
  for (int i = 0; i < in.num_clip_planes; ++i) {
    const glm::dvec4& pl = in.clip_planes[i];
    // Scale by the largest component first, so a tiny (even denormal) normal still normalises;
    // a positive scale never changes which side a point is on.
    const glm::dvec3 n0(pl);
    const double m = std::max({std::fabs(n0.x), std::fabs(n0.y), std::fabs(n0.z)});
    const glm::dvec3 n = n0 / m;
    const double len = glm::length(n);
    double d = (pl.w / m + glm::dot(n, cam)) / len;
    d = std::clamp(d, -1e30, 1e30);  // a plane that far away keeps every point on one side
    f.planes[size_t(i)] = glm::vec4(glm::vec3(n / len), float(d));
    f.plane_offset_d[size_t(i)] = d;
  }
  k.flags = (in.diffuse_only ? TS_LIGHT_FLAG_DIFFUSE_ONLY : 0u) |
            (uint32_t(in.stencil_mask) << TS_LIGHT_STENCIL_SHIFT) |
            (uint32_t(in.num_clip_planes) << TS_LIGHT_PLANES_SHIFT);

  // Float rounding of positions, the threshold and the reconstruction can move the kernel's
  // zero crossing by a few ulps of the distances involved; inflate every volume by far more.
  const double scale = R + glm::length(p) + (f.type == TS_LIGHT_LINE ? glm::length(line_end - p) : 0.0);
  f.margin = float(1e-4 * scale + 1e-6);
  f.reach = float(R) + f.margin;
  f.seg_a = f.seg_b = toFloat(p);
  f.sphere_center = toFloat(p);
  f.sphere_radius = f.reach;

  if (f.type == TS_LIGHT_SPOT) {
    const glm::dvec3 d = glm::normalize(in.direction);
    for (int c = 0; c < 3; ++c) k.axis[c] = float(d[c]);
    const double outer = glm::radians(std::clamp(in.outer_angle_deg, 0.0, 180.0));
    const double inner = glm::radians(std::clamp(std::min(in.inner_angle_deg, in.outer_angle_deg), 0.0, 180.0));
    const double cos_o = std::cos(outer), cos_i = std::cos(inner);
    const double scale_s = 1.0 / std::max(TS_SPOT_MIN_COS_DELTA, cos_i - cos_o);
    k.spot_scale = float(scale_s);
    k.spot_offset = float(-cos_o * scale_s);
    f.spot_axis = glm::vec3(d);
    // Cone volume for culling, widened by a small angle for float rounding of the shape term.
    const double theta = std::min(outer + 1e-3, std::numbers::pi);
    f.spot_cos_outer = float(std::cos(theta));
    f.spot_sin_outer = float(std::sin(theta));
    // Tight bounding sphere of the spherical sector (SHADING_REFERENCE 3.4).
    if (theta <= std::numbers::pi / 4) {
      const double r = R / (2.0 * std::cos(theta));
      f.sphere_center = toFloat(p + d * r);
      f.sphere_radius = float(r) + f.margin;
    } else if (theta <= std::numbers::pi / 2) {
      f.sphere_center = toFloat(p + d * (R * std::cos(theta)));
      f.sphere_radius = float(R * std::sin(theta)) + f.margin;
    }
  } else if (f.type == TS_LIGHT_LINE) {
    const glm::dvec3 e = line_end;
    const glm::dvec3 ab = e - p;
    const double len2 = glm::dot(ab, ab);
    for (int c = 0; c < 3; ++c) k.axis[c] = float(ab[c]);
    k.line_inv_len2 = len2 < TS_LINE_MIN_LENGTH2 ? 0.0f : float(1.0 / len2);
    f.seg_b = len2 < TS_LINE_MIN_LENGTH2 ? f.seg_a : toFloat(e);
    f.sphere_center = toFloat((p + e) * 0.5);
    f.sphere_radius = float(std::sqrt(len2) * 0.5) + f.reach;
  }
  return Conversion::Ok;
}

// The pixel rectangle of the bounding sphere's box: the box's corners projected (a projective map
// keeps convexity where w > 0, so their hull bounds the box's image), widened by a pixel.
static void screenRect(const FrameLight& f, const Camera& camera, const glm::dvec3& cam_pos, int width,
                       int height, FrameLight* out) {
  out->rect_x0 = 0;
  out->rect_y0 = 0;
  out->rect_x1 = width;
  out->rect_y1 = height;
  const double r = double(f.sphere_radius) * 1.001 + 1e-6;
  double x_lo = INFINITY, x_hi = -INFINITY, y_lo = INFINITY, y_hi = -INFINITY;
  for (int i = 0; i < 8; ++i) {
    const glm::dvec3 corner = glm::dvec3(f.sphere_center) + cam_pos +
                              glm::dvec3((i & 1) ? r : -r, (i & 2) ? r : -r, (i & 4) ? r : -r);
    const glm::dvec4 clip = camera.world_to_ndc * glm::dvec4(corner, 1.0);
    if (!(clip.w > 1e-9 * (std::fabs(clip.x) + std::fabs(clip.y) + std::fabs(clip.z) + 1e-30))) return;
    const double px = (clip.x / clip.w + 1.0) * 0.5 * width, py = (1.0 - clip.y / clip.w) * 0.5 * height;
    x_lo = std::min(x_lo, px);
    x_hi = std::max(x_hi, px);
    y_lo = std::min(y_lo, py);
    y_hi = std::max(y_hi, py);
  }
  if (!std::isfinite(x_lo + x_hi + y_lo + y_hi)) return;
  out->rect_x0 = int(std::clamp(std::floor(x_lo) - 1.0, 0.0, double(width)));
  out->rect_x1 = int(std::clamp(std::ceil(x_hi) + 2.0, 0.0, double(width)));
  out->rect_y0 = int(std::clamp(std::floor(y_lo) - 1.0, 0.0, double(height)));
  out->rect_y1 = int(std::clamp(std::ceil(y_hi) + 2.0, 0.0, double(height)));
}

double attenuationCutoffRadius(double radius, double cutoff) {
  if (!(cutoff > 0.0)) return radius;
  const double far = 1.0 / (TS_ATT_BIAS + radius * radius);
  const double half = 1.0 / (TS_ATT_BIAS + 0.25 * radius * radius) - far;  // att at R / 2
  return std::sqrt(std::max(0.0, 1.0 / (std::min(cutoff, 1.0) * half + far) - TS_ATT_BIAS));
}

bool prepareFrame(const GBufferView& gbuffer, const LightList& lights, FrameSetup* out, std::string* err,
                  bool camera_cull, double attenuation_cutoff) {
  CameraRelative camera;
  if (!makeCameraRelative(gbuffer.camera, &camera, err)) return false;
  // From here on nothing fails: *out is overwritten field by field, and its light lists keep
  // their capacity, so a renderer that passes the same FrameSetup every frame allocates (and
  // page-faults in) nothing after the first frame.
  FrameSetup& s = *out;
  s.camera = camera;
  s.constants = makeFrameConstants(s.camera, gbuffer.width, gbuffer.height, gbuffer.irradiance_scale);
  s.tables = makeUnpackTables();
  s.lights_in_file = lights.lights.size();
  s.lights_dropped_zero_radius = 0;
  s.lights_outside_camera = 0;
  for (auto& list : s.lights) list.clear();
  const RegionBounds screen = regionBounds(s.camera, gbuffer.width, gbuffer.height, 0, 0, gbuffer.width,
                                           gbuffer.height, 0, kMaxGeometryDepth24);
  const ViewBox view = viewBox(s.camera, gbuffer.width, gbuffer.height);
  for (size_t i = 0; i < lights.lights.size(); ++i) {
    // Converted in place at the end of its type's list (no copy of the 320-byte record), removed
    // again if it cannot contribute.
    std::vector<FrameLight>& list = s.lights[size_t(lights.lights[i].type)];
    FrameLight& f = list.emplace_back();
    const Conversion c = convertLight(lights.lights[i], uint32_t(i), s.camera.position, view, attenuation_cutoff, &f);
    if (c == Conversion::ZeroRadius) {
      list.pop_back();
      ++s.lights_dropped_zero_radius;
      continue;
    }
    if (c == Conversion::OutsideView) {
      list.pop_back();
      ++s.lights_outside_camera;
      continue;
    }
    screenRect(f, gbuffer.camera, s.camera.position, gbuffer.width, gbuffer.height, &f);
    f.cull_inputs_finite = lightCullInputsFinite(f) ? 1 : 0;
    if (camera_cull && !lightTouchesRegion(f, screen)) {
      list.pop_back();
      ++s.lights_outside_camera;
      continue;
    }
  }
  return true;
}

}  // namespace tileshade
