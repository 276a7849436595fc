// scene/default_scene_props.cpp — the default scene's ground, lamps, trees, people and street dressing.
#include <algorithm>

#include "scene/default_scene_internal.h"

namespace tileshade::dscene {

static constexpr double kPi = 3.14159265358979323846;

static Prim box(const glm::dvec3& lo, const glm::dvec3& hi, Surf s, uint8_t stencil, const glm::dvec3& c) {
  Prim p;
  p.shape = Shape::Box;
  p.surf = s;
  p.stencil = stencil;
  p.a = lo;
  p.b = hi;
  p.color = c;
  return p;
}

static Prim round(Shape shape, const glm::dvec3& a, const glm::dvec3& b, double r, Surf s, uint8_t stencil,
                  const glm::dvec3& c) {
  Prim p;
  p.shape = shape;
  p.surf = s;
  p.stencil = stencil;
  p.a = a;
  p.b = b;
  p.r = r;
  p.color = c;
  return p;
}

static Prim sphere(const glm::dvec3& c, double r, Surf s, uint8_t stencil, const glm::dvec3& color) {
  return round(Shape::Sphere, c, c, r, s, stencil, color);
}

glm::dvec3 stringPoint(const StringRun& s, double t) {
  return glm::mix(s.a, s.b, t) - glm::dvec3(0.0, s.sag * 4.0 * t * (1.0 - t), 0.0);
}

static void addGround(Layout* L) {
  const double zf = L->z_far - 12.0, zn = L->z_near + 10.0;
  L->prims.push_back(box({-45, -1, zf}, {45, 0, zn}, Surf::Cobble, kStencilGround, {0.16, 0.15, 0.14}));
  const glm::dvec3 slab(0.3, 0.29, 0.27);
  L->prims.push_back(box({-7.7, -1, zf}, {-L->street_half, 0.15, zn}, Surf::Sidewalk, kStencilGround, slab));
  L->prims.push_back(box({L->street_half, -1, zf}, {7.7, 0.15, zn}, Surf::Sidewalk, kStencilGround, slab));
}

static void addLamps(Layout* L, Rng& rng) {
  const glm::dvec3 metal(0.3, 0.31, 0.33);
  for (int side = -1; side <= 1; side += 2) {
    for (double z = side < 0 ? 16.0 : 9.0; z > L->z_far + 4.0; z -= 14.0) {
      const double x = side * 5.3, hx = side * 4.45;
      const glm::dvec3 head(hx, 5.0, z);
      const bool globe = rng.uniform() < 0.5;
      L->lamps.push_back({head, {x, 0.15, z}, globe});
      L->prims.push_back(round(Shape::Cylinder, {x, 0.15, z}, {x, 0.75, z}, 0.13, Surf::Metal, kStencilProp, metal));
      L->prims.push_back(round(Shape::Cylinder, {x, 0.7, z}, {x, 5.35, z}, 0.065, Surf::Metal, kStencilProp, metal));
      L->prims.push_back(round(Shape::Cylinder, {x, 5.3, z}, {hx, 5.3, z}, 0.035, Surf::Metal, kStencilProp, metal));
      if (globe) {
        L->prims.push_back(round(Shape::Cylinder, {hx, 5.12, z}, {hx, 5.32, z}, 0.12, Surf::Metal, kStencilProp, metal));
        Prim g = sphere(head, 0.24, Surf::Shade, kStencilProp, {0.9, 0.8, 0.62});
        g.param = 0.55;
        L->prims.push_back(g);
      } else {
        L->prims.push_back(round(Shape::Cylinder, {hx, 5.1, z}, {hx, 5.24, z}, 0.32, Surf::DarkMetal, kStencilProp,
                                 {0.08, 0.09, 0.09}));
        Prim b = sphere({hx, 5.04, z}, 0.1, Surf::Bulb, kStencilProp, {1.0, 0.8, 0.5});
        b.param = 1.0;
        L->prims.push_back(b);
      }
    }
  }
}

static void addTree(Layout* L, Rng& rng, const glm::dvec3& base, double trunk_h, double R) {
  L->trees.push_back({base, trunk_h, R});
  const glm::dvec3 bark(0.09, 0.065, 0.045);
  L->prims.push_back(round(Shape::Cylinder, base, base + glm::dvec3(0, trunk_h + 0.6 * R, 0), 0.16, Surf::Bark,
                           kStencilFoliage, bark));
  const glm::dvec3 c = base + glm::dvec3(0, trunk_h + 0.75 * R, 0);
  for (int k = 0; k < 3; ++k) {
    const double a = rng.range(0, 2 * kPi);
    L->prims.push_back(round(Shape::Cylinder, base + glm::dvec3(0, trunk_h * 0.8, 0),
                             c + glm::dvec3(std::cos(a), rng.range(-0.2, 0.4), std::sin(a)) * (0.6 * R), 0.06,
                             Surf::Bark, kStencilFoliage, bark));
  }
  const int clumps = 40;
  for (int k = 0; k < clumps; ++k) {
    glm::dvec3 off;
    do {
      off = glm::dvec3(rng.range(-1, 1), rng.range(-1, 1), rng.range(-1, 1));
    } while (glm::dot(off, off) > 1.0);
    off *= glm::dvec3(0.72 * R, 0.55 * R, 0.72 * R);
    Prim leaf = round(Shape::Leafy, c + off, c + off, R * rng.range(0.26, 0.42), Surf::Foliage, kStencilFoliage,
                      glm::mix(glm::dvec3(0.025, 0.05, 0.015), glm::dvec3(0.06, 0.09, 0.025), rng.uniform()));
    leaf.param = 0.45;
    leaf.var = uint32_t(rng.next());
    L->prims.push_back(leaf);
  }
}

static void addCharacter(Layout* L, Rng& rng, double x, double z) {
  const double h = rng.range(1.6, 1.88), s = h / 1.75;
  const double turn = rng.range(0, 2 * kPi);
  const double facing = z > -12.0 ? kPi + 0.3 * std::sin(turn) : turn;  // near people face the camera
  L->characters.push_back({{x, z > -100 ? (std::fabs(x) > L->street_half ? 0.15 : 0.0) : 0.0, z}, h, facing});
  const glm::dvec3 feet = L->characters.back().feet;
  const glm::dvec3 side(std::cos(facing), 0, std::sin(facing));
  const glm::dvec3 up(0, 1, 0);
  auto at = [&](double lateral, double y) { return feet + side * (lateral * s) + up * (y * s); };
  const uint8_t st = kStencilCharacter;
  const glm::dvec3 trousers = glm::mix(glm::dvec3(0.03, 0.03, 0.04), glm::dvec3(0.12, 0.1, 0.08), rng.uniform());
  const glm::dvec3 top = rng.uniform() < 0.5
                             ? glm::dvec3(rng.range(0.05, 0.5), rng.range(0.03, 0.2), rng.range(0.02, 0.3))
                             : glm::dvec3(rng.range(0.02, 0.1));
  const Surf top_surf = rng.uniform() < 0.4 ? Surf::Leather : Surf::Cloth;
  const glm::dvec3 skin = glm::mix(glm::dvec3(0.12, 0.06, 0.04), glm::dvec3(0.6, 0.4, 0.3), rng.uniform());
  for (int k = -1; k <= 1; k += 2) {
    L->prims.push_back(round(Shape::Capsule, at(0.1 * k, 0.08), at(0.1 * k, 0.86), 0.075 * s, Surf::Cloth, st, trousers));
    L->prims.push_back(round(Shape::Capsule, at(0.26 * k, 1.36), at(0.3 * k, 0.88), 0.055 * s, top_surf, st, top));
    L->prims.push_back(sphere(at(0.3 * k, 0.8), 0.05 * s, Surf::Skin, st, skin));
  }
  L->prims.push_back(round(Shape::Capsule, at(0, 0.98), at(0, 1.34), 0.19 * s, top_surf, st, top));
  L->prims.push_back(round(Shape::Cylinder, at(0, 0.9), at(0, 0.96), 0.185 * s, Surf::Metal, st, {0.6, 0.5, 0.3}));
  L->prims.push_back(round(Shape::Capsule, at(0, 1.45), at(0, 1.53), 0.045 * s, Surf::Skin, st, skin));
  Prim head = sphere(at(0, 1.63), 0.11 * s, Surf::Skin, st, skin);
  head.param = 0.5;
  L->prims.push_back(head);
  L->prims.push_back(sphere(at(0, 1.66) - glm::dvec3(side.z, 0, -side.x) * (0.015 * s), 0.105 * s, Surf::Hair, st,
                            glm::dvec3(rng.range(0.01, 0.2), rng.range(0.01, 0.1), 0.01)));
}

static void addStreetDressing(Layout* L, Rng& rng) {
  // String lights zig-zagging over the street.
  for (int k = 0; k < 8; ++k) {
    const double za = -2.0 - 7.5 * k + rng.range(-1, 1), zb = za - rng.range(3, 6);
    const bool flip = (k & 1) != 0;
    StringRun run{{flip ? 6.9 : -6.9, rng.range(6.0, 7.0), za}, {flip ? -6.9 : 6.9, rng.range(6.0, 7.0), zb},
                  rng.range(0.6, 1.1), 26};
    L->strings.push_back(run);
    for (int i = 0; i < run.bulbs; ++i) {
      Prim b = sphere(stringPoint(run, (i + 0.5) / run.bulbs), 0.045, Surf::Bulb, kStencilProp, {1.0, 0.75, 0.45});
      b.param = 0.6;
      L->prims.push_back(b);
    }
  }
  // Railing between the left pavement and the courtyard, with a gate gap.
  const glm::dvec3 iron(0.25, 0.25, 0.27);
  const double x = -7.5, gate_c = 0.5 * (L->court_z0 + L->court_z1), gate0 = gate_c - 1.2, gate1 = gate_c + 1.2;
  for (int seg = 0; seg < 2; ++seg) {
    const double z0 = seg == 0 ? L->court_z0 : gate1, z1 = seg == 0 ? gate0 : L->court_z1;
    for (double y : {0.35, 1.15})
      L->prims.push_back(round(Shape::Cylinder, {x, y, z0}, {x, y, z1}, 0.025, Surf::Metal, kStencilProp, iron));
    for (double z = z0 + 0.1; z < z1; z += 0.2)
      L->prims.push_back(round(Shape::Cylinder, {x, 0.15, z}, {x, 1.2, z}, 0.012, Surf::Metal, kStencilProp, iron));
  }
  // Bollards on the right pavement.
  for (double z = -25.0; z > -36.0; z -= 2.2) {
    L->prims.push_back(round(Shape::Cylinder, {4.8, 0.15, z}, {4.8, 0.9, z}, 0.09, Surf::Metal, kStencilProp,
                             {0.7, 0.6, 0.4}));
    L->prims.push_back(sphere({4.8, 0.9, z}, 0.09, Surf::Metal, kStencilProp, {0.7, 0.6, 0.4}));
  }
  // Courtyard lanterns: translucent shades on posts.
  for (int k = 0; k < 3; ++k) {
    const glm::dvec3 p(-9.0 - 3.5 * k, 0.0, L->court_z0 + 3.0 + 4.2 * k);
    L->prims.push_back(round(Shape::Cylinder, p, p + glm::dvec3(0, 2.6, 0), 0.04, Surf::Metal, kStencilProp, iron));
    Prim shade = round(Shape::Capsule, p + glm::dvec3(0, 2.75, 0), p + glm::dvec3(0, 3.0, 0), 0.16, Surf::Shade,
                       kStencilProp, {0.95, 0.55, 0.25});
    shade.param = 0.35;
    L->prims.push_back(shade);
    L->decor.push_back({LightType::Point, p + glm::dvec3(0, 2.88, 0), {0, -1, 0}, {1.0, 0.6, 0.3}, 2.5, 5.0, -1, 0});
  }
  // Planters with bushes beside some doors.
  for (const Facade& f : L->facades) {
    if (f.axis != 0) continue;
    for (int c = 0; c < f.cols; ++c) {
      const OpeningRect o = facadeOpening(f, c, 0);
      if (o.kind != Opening::Door || hashUnit(f.seed, c, 0, 31) > 0.5) continue;
      const double u = o.u_hi + 0.45;
      const glm::dvec3 p0 = facePoint(f, u - 0.3, 0.15, 0.05), p1 = facePoint(f, u + 0.3, 0.6, 0.55);
      L->prims.push_back(box(glm::min(p0, p1), glm::max(p0, p1), Surf::Wood, kStencilProp, {0.15, 0.09, 0.05}));
      for (int k = 0; k < 4; ++k) {
        Prim leaf = round(Shape::Leafy, facePoint(f, u + rng.range(-0.2, 0.2), 0.85 + rng.range(0, 0.3),
                                                  0.3 + rng.range(-0.1, 0.1)),
                          {}, rng.range(0.22, 0.34), Surf::Foliage, kStencilFoliage, {0.04, 0.09, 0.03});
        leaf.b = leaf.a;
        leaf.param = 0.33;
        leaf.var = uint32_t(rng.next());
        L->prims.push_back(leaf);
      }
    }
  }
}

void addProps(Layout* L, Rng& rng) {
  addGround(L);
  addLamps(L, rng);
  addTree(L, rng, {-12.0, 0, -16.0}, 3.0, 2.6);
  addTree(L, rng, {-15.5, 0, -22.0}, 3.4, 2.4);
  addTree(L, rng, {-9.8, 0, -23.5}, 2.6, 1.9);
  addTree(L, rng, {5.7, 0.15, -5.0}, 3.3, 2.3);
  addTree(L, rng, {5.9, 0.15, -47.0}, 2.9, 1.6);
  addTree(L, rng, {-5.9, 0.15, -62.0}, 2.9, 1.5);
  addTree(L, rng, {5.9, 0.15, -89.0}, 2.9, 1.6);
  addTree(L, rng, {-5.9, 0.15, -110.0}, 2.9, 1.5);
  const double spots[][2] = {{-1.4, 2.6}, {3.6, -3.5}, {-5.8, -8.0}, {6.0, -15.5}, {0.8, -20.0}, {2.2, -9.0},
                             {-3.2, -26.0}, {-12.0, -19.0}, {4.4, -34.0}, {-0.6, -46.0}, {2.4, -60.0}};
  for (const auto& s : spots) addCharacter(L, rng, s[0] + rng.range(-0.4, 0.4), s[1] + rng.range(-1, 1));
  addStreetDressing(L, rng);
  for (const Tree& t : L->trees) {
    const glm::dvec3 c = t.base + glm::dvec3(0, t.canopy_y + 0.75 * t.canopy_r, 0);
    L->decor.push_back({LightType::Spot, t.base + glm::dvec3(0.3, 0.1, 0.3), {0, 1, 0}, {0.85, 1.0, 0.75}, 4.0, 8.0, -1,
                        uint8_t(t.base.x < -8 ? kStencilFoliage : 0)});
    for (int k = 0; k < 4; ++k) {
      const double a = kPi * 0.5 * k + 0.4;
      L->decor.push_back({LightType::Point, c + glm::dvec3(std::cos(a), -0.3, std::sin(a)) * (0.8 * t.canopy_r),
                          {0, -1, 0}, {1.0, 0.85, 0.6}, 0.4, 1.6, -1, 0});
    }
  }
}

Layout buildLayout(uint64_t seed) {
  Layout L;
  Rng rng(seed);
  addBuildings(&L, rng);
  addProps(&L, rng);
  return L;
}

}  // namespace tileshade::dscene
