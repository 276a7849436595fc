// scene/default_scene_lights.cpp — the default scene's lights, clustered on its lamps, windows and signs.
#include <algorithm>

#include "scene/default_scene_internal.h"
#include "scene/light_builders.h"

namespace tileshade::dscene {

namespace {

enum Category { kLampSpot, kLampBulb, kWindow, kNeon, kString, kDecor, kRim, kFill, kCategories };
/// Share of all lights per category (sums to 1); the counts are rounded by largest remainder.
constexpr double kShare[kCategories] = {0.045, 0.04, 0.27, 0.06, 0.22, 0.08, 0.03, 0.255};

Light point(const glm::dvec3& p, const glm::dvec3& color, double intensity, double radius) {
  return makePointLight(p, color, intensity, radius);
}

Light spot(const glm::dvec3& p, const glm::dvec3& dir, double inner, double outer, const glm::dvec3& color,
           double intensity, double radius) {
  return makeSpotLight(p, dir, std::min(inner, outer), outer, color, intensity, radius);
}

void addClip(Light* l, const glm::dvec4& plane) {
  if (l->num_clip_planes < kMaxClipPlanes) l->clip_planes[l->num_clip_planes++] = plane;
}

glm::dvec3 jitter(Rng& rng, double a) { return glm::dvec3(rng.range(-a, a), rng.range(-a, a), rng.range(-a, a)); }

struct WindowAnchor { int facade; OpeningRect o; Pane pane; };

std::vector<WindowAnchor> windowAnchors(const Layout& L, Rng& rng) {
  std::vector<WindowAnchor> lit, dark;
  for (size_t fi = 0; fi < L.facades.size(); ++fi) {
    const Facade& f = L.facades[fi];
    for (int c = 0; c < f.cols; ++c)
      for (int r = 0; r <= f.floors; ++r) {
        const OpeningRect o = facadeOpening(f, c, r);
        const Pane p = openingPane(f, o);
        (p == Pane::DarkGlass || p == Pane::DoorWood ? dark : lit).push_back({int(fi), o, p});
      }
  }
  for (auto* list : {&lit, &dark})  // Fisher-Yates with our own generator
    for (size_t i = list->size(); i > 1; --i) std::swap((*list)[i - 1], (*list)[size_t(rng.below(int(i)))]);
  lit.insert(lit.end(), dark.begin(), dark.end());
  return lit;
}

void windowLights(const Layout& L, int count, Rng& rng, std::vector<Light>* out) {
  const std::vector<WindowAnchor> anchors = windowAnchors(L, rng);
  if (anchors.empty()) return;
  for (int j = 0; j < count; ++j) {
    const WindowAnchor& a = anchors[size_t(j) % anchors.size()];
    const int variant = j / int(anchors.size());
    const Facade& f = L.facades[size_t(a.facade)];
    const double uc = 0.5 * (a.o.u_lo + a.o.u_hi), yc = 0.5 * (a.o.y_lo + a.o.y_hi);
    const double du = variant == 0 ? 0.0 : rng.range(-0.45, 0.45) * (a.o.u_hi - a.o.u_lo);
    const double w = variant == 0 ? 0.35 : rng.range(0.15, 0.9);
    Light l;
    switch (a.pane) {
      case Pane::ShopLit:
        l = point(facePoint(f, uc + du, yc, w), {1.0, rng.range(0.75, 0.9), rng.range(0.5, 0.7)},
                  rng.range(3.0, 5.0), rng.range(5.0, 6.5));
        break;
      case Pane::LitWindow:
      case Pane::Curtain:
        l = point(facePoint(f, uc + du, yc + 0.2, w), {1.0, rng.range(0.55, 0.8), rng.range(0.25, 0.5)},
                  rng.range(2.0, 3.5), rng.range(3.5, 5.0));
        break;
      default:
        l = point(facePoint(f, uc + du, yc, w), {0.55, 0.65, 1.0}, rng.range(0.5, 1.0), rng.range(2.5, 3.5));
        break;
    }
    // The light stays on the street side of the wall (just behind the back of the recess).
    addClip(&l, facadeClipPlane(f, a.o.depth + 0.02));
    l.diffuse_only = rng.uniform() < 0.15;
    out->push_back(l);
  }
}

void lampLights(const Layout& L, int spots, int bulbs, Rng& rng, std::vector<Light>* out) {
  if (L.lamps.empty()) return;
  const int n = int(L.lamps.size());
  for (int j = 0; j < spots; ++j) {
    const Lamp& lamp = L.lamps[size_t(j % n)];
    const int variant = j / n;
    const double side = lamp.head.x < 0 ? -1.0 : 1.0;
    const glm::dvec3 warm = (j % 3 == 0) ? glm::dvec3(0.85, 0.9, 1.0) : glm::dvec3(1.0, 0.72, 0.42);
    if (variant == 0) {
      out->push_back(spot(lamp.head - glm::dvec3(0, 0.12, 0), {-side * 0.15, -1.0, rng.range(-0.05, 0.05)},
                          rng.range(28, 38), rng.range(52, 62), warm, rng.range(40, 55), rng.range(14, 16)));
    } else {
      // Secondary beams washing the pavement and the facade behind the lamp.
      const double outer = rng.range(30, 45);
      const double inner = variant == 1 && (j & 1) ? outer : outer * rng.range(0.5, 0.8);
      out->push_back(spot(lamp.head - glm::dvec3(0, 0.15, 0) + jitter(rng, 0.05),
                          {side * rng.range(0.4, 0.9), -1.0, rng.range(-0.3, 0.3)}, inner, outer, warm,
                          rng.range(15, 25), rng.range(9, 12)));
    }
  }
  for (int j = 0; j < bulbs; ++j) {
    const Lamp& lamp = L.lamps[size_t(j % n)];
    const glm::dvec3 p = lamp.head + (j < n ? glm::dvec3(0.0) : jitter(rng, 0.12));
    out->push_back(point(p, {1.0, 0.8, 0.55}, rng.range(2.0, 3.0), rng.range(2.5, 3.5)));
  }
}

void neonLights(const Layout& L, int count, Rng& rng, std::vector<Light>* out) {
  for (int j = 0; j < count; ++j) {
    NeonSeg s{{-6.5, 3.5, -10.0}, {-6.5, 3.5, -12.0}, {1.0, 0.2, 0.6}};
    if (!L.neons.empty()) s = L.neons[size_t(j) % L.neons.size()];
    const glm::dvec3 off = j < int(L.neons.size()) ? glm::dvec3(0.0) : jitter(rng, 0.06);
    Light l = point(s.a + off, s.color, rng.range(3.0, 5.0), rng.range(2.5, 3.8));
    l.type = LightType::Line;
    l.end = s.b + off;
    out->push_back(l);
  }
}

void stringLights(const Layout& L, int count, Rng& rng, std::vector<Light>* out) {
  const int runs = std::max<int>(1, int(L.strings.size()));
  const glm::dvec3 palette[] = {{1.0, 0.8, 0.5}, {1.0, 0.8, 0.5}, {1.0, 0.3, 0.2}, {0.3, 0.6, 1.0}, {0.4, 1.0, 0.4}};
  for (int r = 0; r < runs; ++r) {
    const int k = count / runs + (r < count % runs ? 1 : 0);
    StringRun s{{-6.9, 6.5, -5.0}, {6.9, 6.5, -9.0}, 0.8, 0};
    if (!L.strings.empty()) s = L.strings[size_t(r)];
    for (int i = 0; i < k; ++i) {
      const glm::dvec3 p = stringPoint(s, (i + 0.5) / k) - glm::dvec3(0, 0.06, 0);
      out->push_back(point(p, palette[rng.below(5)], rng.range(0.5, 1.0), rng.range(2.2, 3.2)));
    }
  }
}

void decorLights(const Layout& L, int count, Rng& rng, std::vector<Light>* out) {
  for (int j = 0; j < count; ++j) {
    Decor d{LightType::Point, {0.0, 3.0, -20.0}, {0, -1, 0}, {1, 0.8, 0.6}, 1.0, 3.0, -1, 0};
    if (!L.decor.empty()) d = L.decor[size_t(j) % L.decor.size()];
    const bool repeat = j >= int(L.decor.size());
    const glm::dvec3 p = d.pos + (repeat ? jitter(rng, 0.25) : glm::dvec3(0.0));
    Light l = d.type == LightType::Spot
                  ? spot(p, d.dir + (repeat ? jitter(rng, 0.3) : glm::dvec3(0.0)), 18, 32, d.color, d.intensity, d.radius)
                  : point(p, d.color, d.intensity, d.radius);
    l.stencil_mask = d.stencil_mask;
    if (d.clip_facade >= 0) {
      // Door lamp: in front of its wall, within 3 m of the door along it, below 4.5 m.
      const Facade& f = L.facades[size_t(d.clip_facade)];
      const int ua = facadeUAxis(f);
      glm::dvec3 e(0.0);
      e[ua] = 1.0;
      const double u = d.pos[ua];
      addClip(&l, facadeClipPlane(f, 0.5));
      addClip(&l, glm::dvec4(e, -(u - 3.0)));
      addClip(&l, glm::dvec4(-e, u + 3.0));
      addClip(&l, glm::dvec4(0.0, -1.0, 0.0, 4.5));
    }
    out->push_back(l);
  }
}

void rimLights(const Layout& L, int count, Rng& rng, const glm::dvec3& eye, std::vector<Light>* out) {
  for (int j = 0; j < count; ++j) {
    Character c{{0.0, 0.0, -10.0}, 1.75, 0.0};
    if (!L.characters.empty()) c = L.characters[size_t(j) % L.characters.size()];
    glm::dvec3 away = c.feet - eye;
    away.y = 0;
    away = glm::length(away) > 1e-6 ? glm::normalize(away) : glm::dvec3(0, 0, -1);
    const glm::dvec3 lateral(-away.z, 0, away.x);
    const double s = (j / std::max<int>(1, int(L.characters.size()))) % 2 == 0 ? 1.0 : -1.0;
    const glm::dvec3 chest = c.feet + glm::dvec3(0, 1.3 * c.height / 1.75, 0);
    const glm::dvec3 p = chest + away * 1.1 + lateral * (0.6 * s) + glm::dvec3(0, 0.6, 0) + jitter(rng, 0.1);
    Light l = spot(p, chest - p, 25, 42, {0.65, 0.8, 1.0}, rng.range(4.0, 6.0), 3.5);
    l.stencil_mask = kStencilCharacter;
    out->push_back(l);
  }
}

void fillLights(const Layout& L, int count, Rng& rng, std::vector<Light>* out) {
  for (int j = 0; j < count; ++j) {
    glm::dvec3 p;
    if (rng.uniform() < 0.12) {
      p = glm::dvec3(rng.range(L.court_x + 1.0, -8.0), rng.range(2.5, 7.0), rng.range(L.court_z0 + 1, L.court_z1 - 1));
    } else {
      p = glm::dvec3(rng.range(-5.5, 5.5), rng.range(2.5, 9.0), rng.range(L.z_far + 5.0, 12.0));
    }
    const bool moon = rng.uniform() < 0.5;
    Light l = point(p, moon ? glm::dvec3(0.5, 0.62, 1.0) : glm::dvec3(1.0, 0.7, 0.45), rng.range(2.0, 4.0),
                    rng.range(7.0, 12.0));
    l.diffuse_only = true;
    const double m = rng.uniform();
    l.stencil_mask = m < 0.2 ? kStencilFacade : (m < 0.3 ? kStencilGround : 0);
    out->push_back(l);
  }
}

}  // namespace

LightList placeLights(const Layout& layout, int num_lights, uint64_t seed, const glm::dvec3& eye) {
  LightList list;
  const int n = std::max(0, num_lights);
  // Largest-remainder rounding so the categories add up to exactly n.
  int counts[kCategories];
  double rem[kCategories];
  int used = 0;
  for (int c = 0; c < kCategories; ++c) {
    const double want = kShare[c] * n;
    counts[c] = int(std::floor(want));
    rem[c] = want - counts[c];
    used += counts[c];
  }
  while (used < n) {
    int best = 0;
    for (int c = 1; c < kCategories; ++c)
      if (rem[c] > rem[best]) best = c;
    ++counts[best];
    rem[best] = -1.0;
    ++used;
  }
  list.lights.reserve(size_t(n));
  auto rng = [&](int c) { return Rng(hashInts(seed, 0x11647, c)); };
  Rng r0 = rng(kLampSpot), r2 = rng(kWindow), r3 = rng(kNeon), r4 = rng(kString), r5 = rng(kDecor),
      r6 = rng(kRim), r7 = rng(kFill);
  lampLights(layout, counts[kLampSpot], counts[kLampBulb], r0, &list.lights);
  windowLights(layout, counts[kWindow], r2, &list.lights);
  neonLights(layout, counts[kNeon], r3, &list.lights);
  stringLights(layout, counts[kString], r4, &list.lights);
  decorLights(layout, counts[kDecor], r5, &list.lights);
  rimLights(layout, counts[kRim], r6, eye, &list.lights);
  fillLights(layout, counts[kFill], r7, &list.lights);
  // Every generator has a fallback anchor, so this only guards the count contract.
  if (list.lights.size() < size_t(n)) fillLights(layout, n - int(list.lights.size()), r7, &list.lights);
  list.lights.resize(size_t(n));
  return list;
}

}  // namespace tileshade::dscene
