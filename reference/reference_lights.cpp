// reference/reference_lights.cpp — light setup, per-pixel light evaluation and culling bounds in double.
#include "reference/reference_lights.h"

#include <algorithm>
#include <cmath>

#include "master_shader/shading_constants.h"
#include "reference/reference_brdf.h"

namespace tileshade::ref {
namespace {

bool finite3(const glm::dvec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

double clampRadiance(double c) {
  return std::fmin(std::fmax(c, 0.0), TS_MAX_LIGHT_RADIANCE);  // fmax maps NaN to 0
}

// Safety margin on a bound: far above double rounding of the positions and of d^2 near R^2, and
// covering the "light at the surface" radius sqrt(TS_MIN_LIGHT_DIST2) = 1e-10 around the apex.
double grow(double r, const glm::dvec3& center) {
  return r * (1.0 + 1e-9) + 1e-9 * glm::length(center) + 1e-9;
}

void setBounds(PreparedLight* pl, const glm::dvec3& center, double radius, glm::dvec3 lo,
               glm::dvec3 hi) {
  pl->bound_center = center;
  pl->bound_radius = grow(radius, center);
  const glm::dvec3 m(pl->bound_radius - radius);
  pl->box_min = glm::max(lo, center - pl->bound_radius) - m;
  pl->box_max = glm::min(hi, center + pl->bound_radius) + m;
}

// Spot bounding sphere of the spherical sector (apex O, axis D, range R, half-angle theta)
// (SHADING_REFERENCE §3.4), never larger than the sphere (O, R).
void spotSphere(const glm::dvec3& O, const glm::dvec3& D, double R, double theta_deg,
                glm::dvec3* c, double* r) {
  const double theta = std::fabs(theta_deg) * (M_PI / 180.0);
  if (!(theta <= M_PI / 2)) {
    *c = O;
    *r = R;
  } else if (theta <= M_PI / 4) {
    const double h = R / (2.0 * std::cos(theta));
    *c = O + D * h;
    *r = h;
  } else {
    *c = O + D * (R * std::cos(theta));
    *r = R * std::sin(theta);
  }
}

}  // namespace

std::vector<PreparedLight> prepareLights(const LightList& lights, const glm::dvec3& cam) {
  std::vector<PreparedLight> out;
  out.reserve(lights.lights.size());
  for (const Light& l : lights.lights) {
    const double R = l.radius;
    if (!(R > 0.0) || !std::isfinite(R)) continue;  // never contributes
    PreparedLight pl;
    pl.type = l.type;
    const glm::dvec3 c = l.color * l.intensity;
    pl.radiance = glm::dvec3(clampRadiance(c.x), clampRadiance(c.y), clampRadiance(c.z));
    pl.threshold = -1.0 / (TS_ATT_BIAS + R * R);
    pl.position = l.position - cam;
    pl.diffuse_only = l.diffuse_only;
    pl.stencil_mask = l.stencil_mask;
    pl.num_clip_planes = l.num_clip_planes < 0 ? 0 : std::min(l.num_clip_planes, kMaxClipPlanes);
    bool ok = finite3(pl.position) && std::isfinite(pl.threshold);
    for (int i = 0; i < pl.num_clip_planes; ++i) {
      const glm::dvec4 p = l.clip_planes[i];
      pl.clip_planes[i] = glm::dvec4(p.x, p.y, p.z, p.w + glm::dot(glm::dvec3(p), cam));
      ok = ok && std::isfinite(pl.clip_planes[i].x) && std::isfinite(pl.clip_planes[i].y) &&
           std::isfinite(pl.clip_planes[i].z) && std::isfinite(pl.clip_planes[i].w);
    }
    const glm::dvec3 rr(R);
    switch (l.type) {
      case LightType::Point:
        setBounds(&pl, pl.position, R, pl.position - rr, pl.position + rr);
        break;
      case LightType::Spot: {
        pl.axis = robustNormalize(l.direction, glm::dvec3(0.0, 0.0, -1.0));
        const double outer = l.outer_angle_deg * (M_PI / 180.0);
        const double inner = std::fmin(l.inner_angle_deg, l.outer_angle_deg) * (M_PI / 180.0);
        const double cos_o = std::cos(outer);
        const double cos_i = std::cos(inner);
        pl.spot_scale = 1.0 / std::fmax(TS_SPOT_MIN_COS_DELTA, cos_i - cos_o);
        pl.spot_offset = -cos_o * pl.spot_scale;
        ok = ok && std::isfinite(pl.spot_scale) && std::isfinite(pl.spot_offset);
        glm::dvec3 sc;
        double sr;
        spotSphere(pl.position, pl.axis, R, l.outer_angle_deg, &sc, &sr);
        setBounds(&pl, sc, sr, pl.position - rr, pl.position + rr);
        break;
      }
      case LightType::Line: {
        pl.ab = (l.end - cam) - pl.position;
        pl.ab2 = glm::dot(pl.ab, pl.ab);
        ok = ok && finite3(pl.ab) && std::isfinite(pl.ab2);
        const glm::dvec3 b = pl.position + pl.ab;
        const glm::dvec3 mid = pl.position + pl.ab * 0.5;
        setBounds(&pl, mid, 0.5 * std::sqrt(pl.ab2) + R, glm::min(pl.position, b) - rr,
                  glm::max(pl.position, b) + rr);
        break;
      }
      default:
        ok = false;
    }
    if (ok) out.push_back(pl);
  }
  return out;
}

bool addLight(const PreparedLight& l, const Surface& s, SpecularModel model, glm::dvec3* rgb) {
  // Masks: stencil, then clip planes.
  if (l.stencil_mask != 0 && (s.stencil & l.stencil_mask) == 0) return false;
  const glm::dvec3& P = s.P;
  for (int i = 0; i < l.num_clip_planes; ++i) {
    const glm::dvec4& c = l.clip_planes[i];
    if (!(c.x * P.x + c.y * P.y + c.z * P.z + c.w >= 0.0)) return false;
  }
  // Light vector.
  glm::dvec3 lv;
  if (l.type == LightType::Line) {
    const double t = l.ab2 < TS_LINE_MIN_LENGTH2 ? 0.0 : saturate(glm::dot(P - l.position, l.ab) / l.ab2);
    lv = l.position + t * l.ab - P;
  } else {
    lv = l.position - P;
  }
  const double d2 = glm::dot(lv, lv);
  double att = std::fmax(0.0, 1.0 / (TS_ATT_BIAS + d2) + l.threshold);
  if (!(att > 0.0)) return false;
  const glm::dvec3 L = d2 < TS_MIN_LIGHT_DIST2 ? s.N : lv / std::sqrt(d2);
  if (l.type == LightType::Spot) {
    const double shape = saturate(glm::dot(l.axis, -L) * l.spot_scale + l.spot_offset);
    att *= shape * shape;
    if (!(att > 0.0)) return false;
  }
  const glm::dvec3 Li = l.radiance * att;
  glm::dvec3 c = diffuseFactor(s.material, s.albedo, s.m, s.N, s.V, L) * Li;
  if (!l.diffuse_only && s.specular) c += specularFactor(s.N, s.V, L, s.f0, s.power, model) * Li;
  *rgb += c;
  return true;
}

bool lightMayTouchBox(const PreparedLight& l, const glm::dvec3& lo, const glm::dvec3& hi) {
  for (int i = 0; i < 3; ++i)
    if (!(l.box_min[i] <= hi[i] && lo[i] <= l.box_max[i])) return false;  // NaN culls
  // Arvo: squared distance from the sphere centre to the box.
  double d2 = 0.0;
  for (int i = 0; i < 3; ++i) {
    const double c = l.bound_center[i];
    const double e = std::fmax(0.0, lo[i] - c) + std::fmax(0.0, c - hi[i]);
    d2 += e * e;
  }
  return d2 <= l.bound_radius * l.bound_radius;
}

}  // namespace tileshade::ref
