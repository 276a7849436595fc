// scene/default_scene_surface.cpp — turns a ray hit into G-buffer words: materials and ambient light.
#include <algorithm>

#include "master_shader/shading_constants.h"
#include "scene/ambient_sky.h"
#include "scene/default_scene_internal.h"

namespace tileshade::dscene {

namespace {

constexpr double kPi = 3.14159265358979323846;

struct Surface {
  glm::dvec3 n{0, 1, 0};
  double smooth = 0.2;
  glm::dvec3 albedo{0.3};  ///< linear
  double spec = 0.0;
  int material = TS_MATERIAL_STANDARD;
  double m = 0.0;
  int envmap = 0;
  double occlusion = 1.0;
};

double sat(double x) { return std::min(std::max(x, 0.0), 1.0); }
double fract(double x) { return x - std::floor(x); }

uint32_t unorm8(double x) { return uint32_t(std::nearbyint(sat(x) * 255.0)); }
/// Linear -> sRGB byte through the decision thresholds between neighbouring codes (no pow per call).
struct SrgbTable {
  double threshold[256];  ///< linear value at which code b begins (b >= 1)
  SrgbTable() {
    threshold[0] = -1.0;
    for (int b = 1; b < 256; ++b) {
      const double e = (b - 0.5) / 255.0;
      threshold[b] = e <= 0.04045 ? e / 12.92 : std::pow((e + 0.055) / 1.055, 2.4);
    }
  }
};
const SrgbTable kSrgb;
uint32_t srgb8(double c) {
  uint32_t lo = 0, hi = 255;  // largest b with threshold[b] <= c
  while (lo < hi) {
    const uint32_t mid = (lo + hi + 1) / 2;
    if (kSrgb.threshold[mid] <= c) lo = mid; else hi = mid - 1;
  }
  return lo;
}

glm::dvec3 bump(const glm::dvec3& n, const glm::dvec3& p, double freq, double amount, uint64_t seed) {
  return glm::normalize(n + noiseVec(p * freq, seed) * amount);
}

/// Wet cobbles: rounded stones in running bond, dark mortar, puddles.
void cobble(const glm::dvec3& p, uint64_t seed, const glm::dvec3& base, Surface* s) {
  const double sw = 0.3, sl = 0.22;
  const double rowf = std::floor(p.z / sl);
  const int64_t row = int64_t(rowf);
  const double off = (row & 1) ? 0.5 * sw : 0.0;
  const double colf = std::floor((p.x + off) / sw);
  const double u = fract((p.x + off) / sw), v = fract(p.z / sl);
  const double eu = std::min(u, 1 - u) * sw, ev = std::min(v, 1 - v) * sl;
  const double stone = hashUnit(seed, int64_t(colf), row, 3);
  const double wet = fbm(p * 0.3, seed + 11, 3);
  if (std::min(eu, ev) < 0.016) {  // mortar joint
    s->albedo = base * 0.45;
    s->n = bump(s->n, p, 60.0, 0.25, seed);
    s->smooth = 0.25 + 0.4 * sat((wet - 0.45) * 4);
    s->spec = 0.03;
  } else {
    const double au = 2 * u - 1, av = 2 * v - 1;
    const double bulge = 0.02 * (0.7 + 0.6 * stone);
    const double au2 = au * au, av2 = av * av;
    const double gu = -8.0 * au2 * au * (1 - av2 * av2) * bulge / sw;
    const double gv = -8.0 * av2 * av * (1 - au2 * au2) * bulge / sl;
    s->n = glm::normalize(glm::dvec3(-gu, 1.0, -gv) + noiseVec(p * 35.0, seed) * 0.07);
    s->albedo = base * (0.65 + 0.7 * stone) * glm::dvec3(1.0 + 0.15 * (stone - 0.5), 1.0, 1.0 - 0.1 * (stone - 0.5));
    s->smooth = 0.45 + 0.3 * sat((wet - 0.4) * 3);
    s->spec = 0.04;
  }
  if (wet > 0.64) {  // standing water: flat, mirror-like, with ripples
    s->n = glm::normalize(glm::dvec3(0, 1, 0) + noiseVec(p * 9.0, seed + 5) * 0.025);
    s->albedo *= 0.55;
    s->smooth = 0.93;
    s->spec = 0.07;
  }
}

void sidewalk(const glm::dvec3& p, const glm::dvec3& n, uint64_t seed, const glm::dvec3& base, Surface* s) {
  if (n.y < 0.5) {  // kerb stone
    s->albedo = base * 0.8;
    s->n = bump(n, p, 30.0, 0.08, seed);
    s->smooth = 0.35;
    s->spec = 0.03;
    return;
  }
  const double size = 0.6;
  const int64_t i = int64_t(std::floor(p.x / size)), k = int64_t(std::floor(p.z / size));
  const double u = fract(p.x / size), v = fract(p.z / size);
  const double slab = hashUnit(seed, i, k, 21);
  const glm::dvec3 tilt = (glm::dvec3(hashUnit(seed, i, k, 22), 0, hashUnit(seed, i, k, 23)) - 0.5) * 0.04;
  const double wet = fbm(p * 0.4, seed + 17, 3);
  const bool joint = std::min(std::min(u, 1 - u), std::min(v, 1 - v)) * size < 0.01;
  s->albedo = base * (joint ? 0.5 : 0.8 + 0.4 * slab) * (0.85 + 0.3 * valueNoise(p * 6.0, seed));
  s->n = glm::normalize(glm::dvec3(0, 1, 0) + tilt + noiseVec(p * 25.0, seed + 1) * 0.05);
  s->smooth = 0.3 + 0.35 * sat((wet - 0.45) * 3);
  s->spec = 0.03;
  if (wet > 0.7) {
    s->n = glm::normalize(glm::dvec3(0, 1, 0) + noiseVec(p * 9.0, seed + 6) * 0.02);
    s->smooth = 0.9;
    s->spec = 0.06;
    s->albedo *= 0.6;
  }
}

/// Brick bond on a facade: u along the face, y up.
void brick(double u, double y, const glm::dvec3& p, const glm::dvec3& n, uint64_t seed, const glm::dvec3& base,
           Surface* s) {
  const double bw = 0.23, bh = 0.077;
  const int64_t row = int64_t(std::floor(y / bh));
  const double off = (row & 1) ? 0.5 * bw : 0.0;
  const int64_t col = int64_t(std::floor((u + off) / bw));
  const double fu = fract((u + off) / bw), fv = fract(y / bh);
  const bool mortar = std::min(fu, 1 - fu) * bw < 0.006 || std::min(fv, 1 - fv) * bh < 0.006;
  const double b = hashUnit(seed, col, row, 41);
  s->albedo = mortar ? glm::dvec3(0.3, 0.28, 0.25) : base * (0.7 + 0.6 * b);
  s->n = bump(n, p, 40.0, mortar ? 0.15 : 0.06, seed);
  s->smooth = 0.15;
}

Surface facadeSurface(const Layout& L, const Prim& prim, const Hit& hit, const glm::dvec3& p, uint64_t seed) {
  const Facade& f = L.facades[size_t(prim.facade)];
  Surface s;
  s.n = hit.n;
  const double u = p[facadeUAxis(f)];
  const double grime = 0.65 + 0.35 * sat(p.y / 2.5);
  if (hit.part == 0 && hit.n.y > 0.5) {  // flat roof
    s.albedo = glm::dvec3(0.06, 0.06, 0.065);
    s.n = bump(hit.n, p, 8.0, 0.08, seed);
    s.smooth = 0.2;
    return s;
  }
  if (hit.part == 2) {
    const OpeningRect o = facadeOpening(f, hit.col, hit.row);
    const double h = hashUnit(f.seed, hit.col, hit.row, 91);
    const double yr = (p.y - o.y_lo) / std::max(1e-6, o.y_hi - o.y_lo);
    s.envmap = 1;
    switch (openingPane(f, o)) {
      case Pane::DarkGlass:
        s.albedo = glm::dvec3(0.015, 0.018, 0.022);
        s.smooth = 0.96;
        s.spec = 0.045;
        s.n = bump(hit.n, p, 2.0, 0.01, seed);
        break;
      case Pane::LitWindow:
        s.material = TS_MATERIAL_EMISSIVE;
        s.albedo = h < 0.15 ? glm::dvec3(0.45, 0.6, 1.0) : glm::mix(glm::dvec3(1.0, 0.55, 0.22), glm::dvec3(1.0, 0.85, 0.6), h);
        s.m = (0.05 + 0.08 * h) * (0.75 + 0.5 * yr) * (0.8 + 0.4 * valueNoise(p * 3.0, f.seed));
        s.smooth = 0.9;
        break;
      case Pane::Curtain:
        s.material = TS_MATERIAL_TRANSLUCENT;
        s.albedo = glm::mix(glm::dvec3(0.6, 0.15, 0.08), glm::dvec3(0.7, 0.6, 0.35), h);
        s.m = 0.3 + 0.5 * h;
        {
          glm::dvec3 fold(0.0);  // vertical folds across the curtain
          fold[facadeUAxis(f)] = 0.35 * std::sin(u * 38.0 + 3.0 * h);
          s.n = glm::normalize(hit.n + fold);
        }
        s.smooth = 0.15;
        break;
      case Pane::ShopLit:
        s.material = TS_MATERIAL_EMISSIVE;
        s.albedo = glm::mix(glm::dvec3(1.0, 0.9, 0.75), glm::dvec3(0.9, 0.7, 0.45), valueNoise(p * 4.0, f.seed + 3));
        s.m = (0.05 + 0.07 * h) * (0.5 + 0.7 * valueNoise(p * glm::dvec3(5, 2, 5), f.seed + 4));
        s.smooth = 0.92;
        s.spec = 0.035;
        break;
      case Pane::DoorWood: {
        const glm::dvec3 paint = h < 0.33 ? glm::dvec3(0.04, 0.12, 0.07)
                                          : (h < 0.66 ? glm::dvec3(0.13, 0.05, 0.03) : glm::dvec3(0.03, 0.05, 0.12));
        const double pu = fract((u - o.u_lo) / (o.u_hi - o.u_lo) * 2.0), pv = fract(yr * 3.0);
        const bool groove = std::min(pu, 1 - pu) < 0.08 || std::min(pv, 1 - pv) < 0.06;
        s.albedo = paint * (groove ? 0.6 : 1.0);
        s.n = bump(hit.n, p, 30.0, groove ? 0.3 : 0.04, seed);
        s.smooth = 0.45;
        s.spec = 0.025;
        s.envmap = 0;
        break;
      }
    }
    s.occlusion = 0.7;
    return s;
  }
  if (f.wall == Surf::Brick && hit.part == 0) {
    brick(u + (hit.n[f.axis] == 0.0 ? p[f.axis] : 0.0), p.y, p, hit.n, f.seed, f.wall_color, &s);
  } else {
    s.albedo = f.wall_color * (0.8 + 0.4 * fbm(p * 0.7, f.seed, 3));
    s.n = bump(hit.n, p, 22.0, 0.05, seed);
    s.smooth = 0.12;
  }
  s.albedo *= grime;
  if (hit.part == 1) s.occlusion = 0.55;
  return s;
}

/// Sign face: a bright border and hashed 3x5 block glyphs on a dark ground.
bool signLit(const Prim& prim, const glm::dvec3& n, const glm::dvec3& p) {
  const glm::dvec3 an = glm::abs(n);
  const int ax = an.x >= an.y && an.x >= an.z ? 0 : (an.y >= an.z ? 1 : 2);
  const int ua = ax == 0 ? 2 : 0;
  const double W = prim.b[ua] - prim.a[ua], H = prim.b.y - prim.a.y;
  if (ax == 1 || W <= 0 || H <= 0) return true;
  const double s = (p[ua] - prim.a[ua]) / W, t = (p.y - prim.a.y) / H;
  if (std::min(s, 1 - s) * W < 0.035 || std::min(t, 1 - t) * H < 0.035) return true;
  const double si = (s - 0.1) / 0.8, ti = (t - 0.18) / 0.64;
  if (si < 0 || si >= 1 || ti < 0 || ti >= 1) return false;
  const bool vertical = H > W;
  const int count = std::max(1, int(vertical ? H / W * 1.2 : W / H * 1.4));
  const double along = vertical ? (1 - ti) * count : si * count;
  const int glyph = int(along);
  double gs = vertical ? si : along - glyph, gt = vertical ? along - glyph : 1 - ti;
  gs = (gs - 0.12) / 0.76;
  gt = (gt - 0.08) / 0.84;
  if (gs < 0 || gs >= 1 || gt < 0 || gt >= 1) return false;
  const uint64_t bits = hashInts(prim.var, glyph, 17) | 0x2492u;  // keep a vertical stroke
  return (bits >> (int(gt * 5) * 3 + int(gs * 3))) & 1u;
}

Surface primSurface(const ShadeContext& ctx, const Prim& prim, const Hit& hit, const glm::dvec3& p) {
  const uint64_t seed = ctx.seed ^ prim.var;
  Surface s;
  s.n = hit.n;
  s.albedo = prim.color;
  switch (prim.surf) {
    case Surf::Cobble: cobble(p, ctx.seed, prim.color, &s); break;
    case Surf::Sidewalk: sidewalk(p, hit.n, ctx.seed, prim.color, &s); break;
    case Surf::Curb: sidewalk(p, glm::dvec3(1, 0, 0), ctx.seed, prim.color, &s); break;
    case Surf::Plaster:
    case Surf::Brick:
    case Surf::Roof:
      if (prim.shape == Shape::Facade) return facadeSurface(*ctx.layout, prim, hit, p, ctx.seed);
      brick(p.x + p.z, p.y, p, hit.n, seed, prim.color, &s);
      break;
    case Surf::Stone:
      s.albedo = prim.color * (0.75 + 0.5 * fbm(p * 3.0, seed, 2));
      s.n = bump(hit.n, p, 25.0, 0.06, seed);
      s.smooth = prim.shape == Shape::Cylinder ? 0.45 : 0.2;
      s.spec = prim.shape == Shape::Cylinder ? 0.03 : 0.0;
      break;
    case Surf::Door:
    case Surf::Wood: {
      const double grain = valueNoise(glm::dvec3(p.x * 3, p.y * 40, p.z * 3), seed);
      s.albedo = prim.color * (0.7 + 0.6 * grain);
      s.n = bump(hit.n, p, 30.0, 0.06, seed);
      s.smooth = 0.3;
      s.spec = 0.02;
      break;
    }
    case Surf::SignPanel:
      s.material = TS_MATERIAL_EMISSIVE;
      s.albedo = prim.color * (signLit(prim, hit.n, p) ? 1.0 : 0.06);
      s.m = prim.param;
      s.smooth = 0.7;
      s.spec = 0.03;
      break;
    case Surf::Neon:
    case Surf::Bulb:
      s.material = TS_MATERIAL_EMISSIVE;
      s.m = prim.param;
      s.smooth = 0.8;
      break;
    case Surf::Metal:
      s.material = TS_MATERIAL_METALLIC;
      s.n = bump(hit.n, p, 50.0, 0.03, seed);
      s.smooth = 0.62 + 0.2 * valueNoise(p * 2.0, seed);
      s.spec = 0.9;
      s.envmap = 2;
      break;
    case Surf::DarkMetal:
      s.smooth = 0.5;
      s.spec = 0.05;
      s.envmap = 2;
      break;
    case Surf::Shade:
    case Surf::Awning: {
      s.material = TS_MATERIAL_TRANSLUCENT;
      s.m = prim.param;
      if (prim.surf == Surf::Awning) {
        const double stripe = fract((p.x + p.z) * 2.5);
        s.albedo = stripe < 0.5 ? prim.color : glm::mix(prim.color, glm::dvec3(0.7, 0.68, 0.6), 0.7);
        s.n = bump(hit.n, p, 20.0, 0.05, seed);
        s.smooth = 0.15;
      } else {
        s.smooth = 0.55;
        s.spec = 0.03;
      }
      break;
    }
    case Surf::Skin:
      s.material = TS_MATERIAL_SKIN;
      s.m = 0.45 + 0.1 * hashUnit(prim.var, 1);
      s.n = bump(hit.n, p, 60.0, 0.04, seed);
      s.smooth = 0.38;
      s.spec = 0.028;
      break;
    case Surf::Cloth:
      s.n = bump(hit.n, p, 90.0, 0.18, seed);
      s.albedo = prim.color * (0.8 + 0.4 * valueNoise(p * 30.0, seed));
      s.smooth = 0.08;
      s.spec = 0.0;
      break;
    case Surf::Leather:
      s.n = bump(hit.n, p, 25.0, 0.15, seed);
      s.smooth = 0.42;
      s.spec = 0.04;
      break;
    case Surf::Hair:
      s.n = bump(hit.n, p, 120.0, 0.4, seed);
      s.smooth = 0.5;
      s.spec = 0.03;
      break;
    case Surf::Foliage:
      s.material = TS_MATERIAL_FOLIAGE;
      s.m = 0.55 + 0.1 * valueNoise(p * 2.0, seed);
      s.n = glm::normalize(hit.n + noiseVec(p * 11.0, seed) * 0.9);
      s.albedo = prim.color * (0.55 + 0.9 * valueNoise(p * 7.0, seed + 1));
      s.smooth = 0.3;
      s.spec = 0.0;
      s.occlusion = hit.part == 1 ? 0.45 : 0.8;
      break;
    case Surf::Bark:
      s.n = bump(hit.n, glm::dvec3(p.x * 4, p.y * 0.5, p.z * 4), 25.0, 0.3, seed);
      s.albedo = prim.color * (0.7 + 0.6 * valueNoise(p * glm::dvec3(20, 2, 20), seed));
      s.smooth = 0.1;
      break;
  }
  if (p.x < -7.7 && s.envmap == 0) s.envmap = 3;  // courtyard probe
  return s;
}

/// Cosine-weighted sky fraction seen in the street's cross-section between the two roof edges.
double canyonSky(const Layout& L, const glm::dvec3& p, const glm::dvec3& n) {
  double fl, hl, fr, hr;
  L.sideWall(-1, p.z, &fl, &hl);
  L.sideWall(1, p.z, &fr, &hr);
  const double xl = -fl, xr = fr;
  const double x = std::min(std::max(p.x, xl + 0.05), xr - 0.05);
  const double a = std::atan2(hr - p.y, xr - x);
  const double b = kPi - std::atan2(hl - p.y, x - xl);
  auto visible = [&](double phi) {
    const double lo = std::max(a, phi - 0.5 * kPi), hi = std::min(b, phi + 0.5 * kPi);
    return hi > lo ? 0.5 * (std::sin(hi - phi) - std::sin(lo - phi)) : 0.0;
  };
  const double nxy = std::sqrt(n.x * n.x + n.y * n.y);
  const double in_plane = nxy > 1e-6 ? visible(std::atan2(n.y, n.x)) : 0.0;
  double v = nxy * in_plane + (1.0 - nxy) * 0.5 * visible(0.5 * kPi);
  if (p.z < L.z_far + 0.5) v = std::max(v, 0.5 * (0.5 + 0.5 * n.y));  // the end wall faces open sky
  return sat(v);
}

}  // namespace

PixelWords shadeHit(const ShadeContext& ctx, const Ray& ray, const Hit& hit) {
  const Prim& prim = ctx.layout->prims[size_t(hit.prim)];
  const glm::dvec3 p = ray.o + hit.t * ray.d;
  Hit h = hit;
  if (glm::dot(h.n, ray.d) > 0) h.n = -h.n;
  Surface s = primSurface(ctx, prim, h, p);
  // Keep shading normals facing the eye (bumps must not turn a visible surface away).
  const glm::dvec3 v = -ray.d;
  const double nv = glm::dot(s.n, v);
  if (nv < 0.05) s.n = glm::normalize(s.n + v * (0.05 - nv));

  // Ambient: sky through the street canyon, shadowed under overhangs (one occlusion ray).
  double vis = canyonSky(*ctx.layout, p, h.n) * s.occlusion;
  const Ray up = makeRay(p + h.n * 2e-3, glm::normalize(h.n + glm::dvec3(0, 1.3, 0)));
  Hit occ;
  if (ctx.bvh->intersect(up, 1e-4, 8.0, &occ)) vis *= 0.3 + 0.7 * std::sqrt(occ.t / 8.0);
  const glm::dvec3 sky = ambientSky(), bounce(0.04, 0.03, 0.018);
  const glm::dvec3 E = sky * (0.15 + 0.85 * vis) + bounce * (0.5 - 0.5 * s.n.y);
  const double inv = 1.0 / ctx.irradiance_scale;

  const glm::dvec3 nb = s.n * 0.5 + 0.5;
  PixelWords w;
  w.gb0 = unorm8(nb.x) | unorm8(nb.y) << 8 | unorm8(nb.z) << 16 | unorm8(s.smooth) << 24;
  w.gb1 = srgb8(s.albedo.r) | srgb8(s.albedo.g) << 8 | srgb8(s.albedo.b) << 16 | unorm8(s.spec) << 24;
  w.gb2 = unorm8(vis) | uint32_t(s.envmap) << 8 | unorm8(s.m) << 16 | uint32_t(s.material) << 24;
  w.gb3 = unorm8(E.r * inv) | unorm8(E.g * inv) << 8 | unorm8(E.b * inv) << 16;
  w.z = prim.stencil;
  return w;
}

}  // namespace tileshade::dscene
