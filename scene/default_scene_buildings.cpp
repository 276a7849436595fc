// scene/default_scene_buildings.cpp — the default scene's buildings: facades, openings, ledges, signs.
#include <algorithm>

#include "scene/default_scene_internal.h"

namespace tileshade::dscene {

// ---- Facade coordinates and openings ---------------------------------------------------------

int facadeUAxis(const Facade& f) { return f.axis == 0 ? 2 : 0; }

glm::dvec3 facadeOutward(const Facade& f) {
  glm::dvec3 n(0.0);
  n[f.axis] = double(f.dir);
  return n;
}

glm::dvec3 facePoint(const Facade& f, double u, double y, double w) {
  glm::dvec3 p(0.0);
  p[f.axis] = f.face + double(f.dir) * w;
  p[facadeUAxis(f)] = u;
  p.y = y;
  return p;
}

glm::dvec4 facadeClipPlane(const Facade& f, double depth) {
  const glm::dvec3 n = facadeOutward(f);
  return glm::dvec4(n, -double(f.dir) * f.face + depth);
}

static bool isDoor(const Facade& f, int col) { return f.door_every > 0 && (col + f.door_offset) % f.door_every == 0; }

OpeningRect facadeOpening(const Facade& f, int col, int row) {
  OpeningRect o;
  o.col = col;
  o.row = row;
  const double uc = f.col_start + (col + 0.5) * f.spacing;
  if (row == 0) {
    if (isDoor(f, col)) {
      o.kind = Opening::Door;
      o.u_lo = uc - 0.65; o.u_hi = uc + 0.65;
      o.y_lo = 0.15; o.y_hi = std::min(2.5, f.ground_h - 0.8);
      o.depth = 0.45;
    } else {
      o.kind = Opening::Shop;
      o.u_lo = uc - 0.5 * (f.spacing - 0.7); o.u_hi = uc + 0.5 * (f.spacing - 0.7);
      o.y_lo = 0.75; o.y_hi = f.ground_h - 0.75;
      o.depth = 0.3;
    }
  } else {
    const double yb = f.ground_h + (row - 1) * f.floor_h;
    o.kind = Opening::Window;
    o.u_lo = uc - 0.5 * f.win_w; o.u_hi = uc + 0.5 * f.win_w;
    o.y_lo = yb + f.sill; o.y_hi = yb + f.sill + f.win_h;
    o.depth = 0.25;
  }
  return o;
}

OpeningRect facadeOpeningAt(const Facade& f, double u, double y) {
  OpeningRect none;
  const double cu = std::floor((u - f.col_start) / f.spacing);
  if (!(cu >= 0 && cu < f.cols) || y < 0) return none;
  int row = 0;
  if (y >= f.ground_h) {
    const double r = std::floor((y - f.ground_h) / f.floor_h);
    if (!(r < f.floors)) return none;
    row = 1 + int(r);
  }
  const OpeningRect o = facadeOpening(f, int(cu), row);
  if (u < o.u_lo || u > o.u_hi || y < o.y_lo || y > o.y_hi) return none;
  return o;
}

Pane openingPane(const Facade& f, const OpeningRect& o) {
  const double h = hashUnit(f.seed, o.col, o.row, 77);
  switch (o.kind) {
    case Opening::Door: return Pane::DoorWood;
    case Opening::Shop: return h < 0.7 ? Pane::ShopLit : Pane::DarkGlass;
    case Opening::Window:
      if (h < f.lit_fraction * 0.6) return Pane::LitWindow;
      if (h < f.lit_fraction) return Pane::Curtain;
      return Pane::DarkGlass;
    case Opening::None: break;
  }
  return Pane::DarkGlass;
}

// ---- Building construction -----------------------------------------------------------------

/// A box in facade coordinates: u in [ua, ub], y in [ya, yb], w (outward from the face) in [wa, wb].
static Prim faceBox(const Facade& f, double ua, double ub, double ya, double yb, double wa, double wb,
                    Surf s, uint8_t stencil, const glm::dvec3& color) {
  const glm::dvec3 p0 = facePoint(f, ua, ya, wa), p1 = facePoint(f, ub, yb, wb);
  Prim p;
  p.shape = Shape::Box;
  p.surf = s;
  p.stencil = stencil;
  p.a = glm::min(p0, p1);
  p.b = glm::max(p0, p1);
  p.color = color;
  return p;
}

static glm::dvec3 pick(Rng& rng, std::initializer_list<glm::dvec3> colors) {
  const int i = rng.below(int(colors.size()));
  return *(colors.begin() + i);
}

static const glm::dvec3 kNeonColors[] = {{1.0, 0.12, 0.55}, {0.1, 0.85, 1.0}, {0.3, 1.0, 0.25},
                                         {1.0, 0.25, 0.08}, {0.75, 0.3, 1.0}, {1.0, 0.8, 0.2}};

static void addSigns(Layout* L, Rng& rng, const Facade& f, int fi) {
  const glm::dvec3 out = facadeOutward(f);
  for (int c = 0; c < f.cols; ++c) {
    const OpeningRect o = facadeOpening(f, c, 0);
    const glm::dvec3 neon = kNeonColors[rng.below(6)];
    const double roll = rng.uniform();
    if (o.kind == Opening::Shop && roll < 0.45) {
      // Fascia sign over the shop window with a neon tube along its lower edge.
      Prim s = faceBox(f, o.u_lo, o.u_hi, o.y_hi + 0.12, o.y_hi + 0.6, 0.0, 0.08, Surf::SignPanel,
                       kStencilSign, glm::mix(neon, glm::dvec3(1.0), 0.35));
      s.param = rng.range(0.12, 0.3);
      s.var = uint32_t(rng.next());
      L->prims.push_back(s);
      Prim tube;
      tube.shape = Shape::Capsule;
      tube.surf = Surf::Neon;
      tube.stencil = kStencilSign;
      tube.a = facePoint(f, o.u_lo + 0.1, o.y_hi + 0.06, 0.12);
      tube.b = facePoint(f, o.u_hi - 0.1, o.y_hi + 0.06, 0.12);
      tube.r = 0.025;
      tube.color = neon;
      tube.param = rng.range(0.5, 1.0);
      L->prims.push_back(tube);
      L->neons.push_back({tube.a + out * 0.08, tube.b + out * 0.08, neon});
    } else if (o.kind == Opening::Shop && roll < 0.7) {
      // Awning: a thin translucent slab with a valance.
      const glm::dvec3 cloth = pick(rng, {{0.5, 0.06, 0.05}, {0.06, 0.25, 0.12}, {0.55, 0.4, 0.1},
                                          {0.08, 0.12, 0.4}});
      const double th = rng.range(0.25, 0.7);
      Prim a = faceBox(f, o.u_lo - 0.15, o.u_hi + 0.15, o.y_hi + 0.25, o.y_hi + 0.3, 0.0, 1.3,
                       Surf::Awning, kStencilFacade, cloth);
      a.param = th;
      L->prims.push_back(a);
      Prim v = faceBox(f, o.u_lo - 0.15, o.u_hi + 0.15, o.y_hi + 0.02, o.y_hi + 0.3, 1.25, 1.3,
                       Surf::Awning, kStencilFacade, cloth);
      v.param = th;
      L->prims.push_back(v);
    }
    if (c + 1 < f.cols && f.floors >= 1 && rng.uniform() < 0.22) {
      // Blade sign sticking out between two columns on the first floor, neon along its edge.
      const double u = f.col_start + (c + 1) * f.spacing;
      const double y0 = f.ground_h + 0.4, y1 = y0 + rng.range(1.2, 2.2);
      Prim b = faceBox(f, u - 0.05, u + 0.05, y0, y1, 0.15, 1.1, Surf::SignPanel, kStencilSign,
                       glm::mix(neon, glm::dvec3(1.0), 0.2));
      b.param = rng.range(0.3, 0.8);
      b.var = uint32_t(rng.next());
      L->prims.push_back(b);
      Prim tube;
      tube.shape = Shape::Capsule;
      tube.surf = Surf::Neon;
      tube.stencil = kStencilSign;
      tube.a = facePoint(f, u, y0, 1.14);
      tube.b = facePoint(f, u, y1, 1.14);
      tube.r = 0.03;
      tube.color = neon;
      tube.param = rng.range(0.6, 1.0);
      L->prims.push_back(tube);
      L->neons.push_back({tube.a + out * 0.06, tube.b + out * 0.06, neon});
    }
    if (o.kind == Opening::Door) {
      Decor d{LightType::Point, facePoint(f, 0.5 * (o.u_lo + o.u_hi), o.y_hi + 0.35, 0.3),
              glm::dvec3(0, -1, 0), glm::dvec3(1.0, 0.7, 0.4), 2.0, 3.5, fi, 0};
      L->decor.push_back(d);
    }
  }
}

static void addFacade(Layout* L, Rng& rng, int axis, int dir, double face, double u0, double u1,
                      double box_depth, int min_floors, int max_floors) {
  Facade f;
  f.axis = axis;
  f.dir = dir;
  f.face = face;
  f.u0 = u0;
  f.u1 = u1;
  f.floors = min_floors + rng.below(max_floors - min_floors + 1);
  f.ground_h = rng.range(3.9, 4.6);
  f.floor_h = rng.range(3.0, 3.5);
  f.spacing = rng.range(2.3, 3.1);
  f.win_w = rng.range(0.9, 1.3);
  f.win_h = rng.range(1.4, 1.9);
  f.sill = rng.range(0.75, 0.95);
  f.cols = std::max(0, int(std::floor((u1 - u0 - 0.8) / f.spacing)));
  f.col_start = u0 + 0.5 * ((u1 - u0) - f.cols * f.spacing);
  f.door_every = 2 + rng.below(3);
  f.door_offset = rng.below(f.door_every);
  f.lit_fraction = rng.range(0.25, 0.6);
  f.seed = rng.next();
  const double parapet = rng.range(0.5, 1.1);
  f.height = f.ground_h + f.floors * f.floor_h + parapet;
  const bool brick = rng.uniform() < 0.3;
  f.wall = brick ? Surf::Brick : Surf::Plaster;
  f.wall_color = brick ? pick(rng, {{0.32, 0.12, 0.07}, {0.26, 0.13, 0.09}, {0.38, 0.2, 0.12}})
                       : pick(rng, {{0.5, 0.36, 0.22}, {0.55, 0.5, 0.4}, {0.5, 0.3, 0.27},
                                    {0.36, 0.36, 0.37}, {0.3, 0.34, 0.42}, {0.45, 0.42, 0.3}});
  const int fi = int(L->facades.size());
  L->facades.push_back(f);

  Prim body = faceBox(f, u0, u1, -1.0, f.height, -box_depth, 0.0, f.wall, kStencilFacade, f.wall_color);
  body.shape = Shape::Facade;
  body.facade = fi;
  body.var = uint32_t(f.seed);
  L->prims.push_back(body);

  const glm::dvec3 stone = glm::mix(f.wall_color, glm::dvec3(0.55, 0.52, 0.47), 0.6);
  // String courses at every floor line, a cornice and a coping at the top.
  for (int k = 1; k <= f.floors; ++k) {
    const double y = f.ground_h + (k - 1) * f.floor_h;
    L->prims.push_back(faceBox(f, u0, u1, y - 0.18, y, 0.0, 0.12, Surf::Stone, kStencilFacade, stone));
  }
  const double top = f.height - parapet;
  L->prims.push_back(faceBox(f, u0, u1, top - 0.45, top, 0.0, 0.38, Surf::Stone, kStencilFacade, stone));
  L->prims.push_back(faceBox(f, u0, u1, f.height - 0.08, f.height + 0.04, -0.3, 0.08, Surf::Stone,
                             kStencilFacade, stone));
  const int style = rng.below(3);
  for (int c = 0; c < f.cols; ++c) {
    for (int row = 1; row <= f.floors; ++row) {
      const OpeningRect o = facadeOpening(f, c, row);
      if (style != 0)
        L->prims.push_back(faceBox(f, o.u_lo - 0.1, o.u_hi + 0.1, o.y_lo - 0.08, o.y_lo, 0.0, 0.1,
                                   Surf::Stone, kStencilFacade, stone));
      if (row >= 2 && hashUnit(f.seed, c, row, 5) < 0.12) {
        // Balcony: slab plus a metal railing.
        L->prims.push_back(faceBox(f, o.u_lo - 0.3, o.u_hi + 0.3, o.y_lo - 0.2, o.y_lo - 0.05, 0.0, 0.8,
                                   Surf::Stone, kStencilFacade, stone));
        const glm::dvec3 metal(0.55, 0.56, 0.58);
        Prim rail;
        rail.shape = Shape::Cylinder;
        rail.surf = Surf::Metal;
        rail.stencil = kStencilProp;
        rail.r = 0.025;
        rail.color = metal;
        rail.a = facePoint(f, o.u_lo - 0.3, o.y_lo + 0.85, 0.76);
        rail.b = facePoint(f, o.u_hi + 0.3, o.y_lo + 0.85, 0.76);
        L->prims.push_back(rail);
        for (int k = 0; k <= 4; ++k) {
          const double u = glm::mix(o.u_lo - 0.28, o.u_hi + 0.28, k / 4.0);
          rail.r = 0.015;
          rail.a = facePoint(f, u, o.y_lo - 0.05, 0.76);
          rail.b = facePoint(f, u, o.y_lo + 0.85, 0.76);
          L->prims.push_back(rail);
        }
      }
    }
    if (style == 1 && c > 0) {
      const double u = f.col_start + c * f.spacing;
      L->prims.push_back(faceBox(f, u - 0.2, u + 0.2, 0.0, f.ground_h - 0.18, 0.0, 0.14, Surf::Stone,
                                 kStencilFacade, stone));
    }
  }
  if (style == 2) {
    // Arcade: round columns in front of the ground floor carrying a lintel.
    for (int c = 0; c <= f.cols; ++c) {
      const double u = f.col_start + c * f.spacing;
      Prim col;
      col.shape = Shape::Cylinder;
      col.surf = Surf::Stone;
      col.stencil = kStencilFacade;
      col.r = 0.17;
      col.color = stone;
      col.a = facePoint(f, u, 0.15, 0.85);
      col.b = facePoint(f, u, f.ground_h - 0.45, 0.85);
      L->prims.push_back(col);
      L->prims.push_back(faceBox(f, u - 0.25, u + 0.25, f.ground_h - 0.6, f.ground_h - 0.45, 0.6, 1.1,
                                 Surf::Stone, kStencilFacade, stone));
    }
    L->prims.push_back(faceBox(f, f.col_start - 0.25, f.col_start + f.cols * f.spacing + 0.25,
                               f.ground_h - 0.45, f.ground_h, 0.0, 1.1, Surf::Stone, kStencilFacade, stone));
  }
  // Ragged roofline: chimneys and the odd water tank near the front edge.
  const int chimneys = rng.below(3);
  for (int k = 0; k < chimneys; ++k) {
    const double u = rng.range(u0 + 0.8, u1 - 0.8), w = rng.range(-2.5, -0.6), h = rng.range(0.8, 2.4);
    L->prims.push_back(faceBox(f, u - 0.35, u + 0.35, f.height - 0.1, f.height + h, w - 0.6, w,
                               Surf::Brick, kStencilFacade, glm::dvec3(0.25, 0.12, 0.08)));
  }
  if (rng.uniform() < 0.3) {
    Prim tank;
    tank.shape = Shape::Cylinder;
    tank.surf = Surf::Wood;
    tank.stencil = kStencilFacade;
    tank.r = rng.range(0.8, 1.3);
    const double u = rng.range(u0 + 1.5, u1 - 1.5);
    tank.a = facePoint(f, u, f.height, -tank.r - 1.5);
    tank.b = facePoint(f, u, f.height + rng.range(1.8, 3.0), -tank.r - 1.5);
    tank.color = glm::dvec3(0.22, 0.15, 0.1);
    L->prims.push_back(tank);
  }
  addSigns(L, rng, L->facades[size_t(fi)], fi);
}

void addBuildings(Layout* L, Rng& rng) {
  const double box_depth = 12.0;
  for (int side = -1; side <= 1; side += 2) {
    double z = L->z_near;
    while (z > L->z_far) {
      double len = rng.range(8.0, 16.0);
      double z1 = std::max(L->z_far, z - len);
      if (side < 0 && z > L->court_z1 && z1 < L->court_z1) z1 = L->court_z1;
      if (L->z_far - z1 > -4.0) z1 = L->z_far;
      if (side < 0 && z <= L->court_z1 + 1e-9 && z > L->court_z0) {
        z = L->court_z0;  // the courtyard gap
        continue;
      }
      const double face = double(side) * (L->face_half + rng.range(-0.25, 0.25));
      const int max_floors = z > -12.0 ? 2 : (side < 0 ? 3 : 4);  // low near the eye: sky shows
      addFacade(L, rng, 0, -side, face, z1, z, box_depth, 1, max_floors);
      z = z1;
    }
  }
  // The courtyard's back building, and the building that closes the street.
  addFacade(L, rng, 0, 1, L->court_x, L->court_z0, L->court_z1, box_depth, 2, 4);
  addFacade(L, rng, 2, 1, L->z_far, -40.0, 40.0, box_depth, 4, 6);
}

void Layout::sideWall(int side, double z, double* face_abs_x, double* height) const {
  *face_abs_x = face_half;
  *height = 12.0;
  for (const Facade& f : facades) {
    if (f.axis != 0 || z < f.u0 || z > f.u1) continue;
    if ((side < 0 && f.dir > 0) || (side > 0 && f.dir < 0)) {
      *face_abs_x = std::fabs(f.face);
      *height = f.height;
      if (std::fabs(f.face) < 10.0) return;  // street-side wall wins over the courtyard's back
    }
  }
}

}  // namespace tileshade::dscene
