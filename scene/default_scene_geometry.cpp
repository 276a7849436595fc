// scene/default_scene_geometry.cpp — ray casting for the default scene: primitives, noise and a BVH.
#include <algorithm>
#include <limits>

#include "scene/default_scene_internal.h"

namespace tileshade::dscene {

// ---- Noise ----------------------------------------------------------------------------------

static double lattice(uint64_t seed, int64_t x, int64_t y, int64_t z) {
  const uint64_t h = mix64(seed ^ (uint64_t(x) * 0x9E3779B97F4A7C15ull) ^ (uint64_t(y) * 0xC2B2AE3D27D4EB4Full) ^
                           (uint64_t(z) * 0x165667B19E3779F9ull));
  return double(h >> 11) * 0x1.0p-53;
}

double valueNoise(const glm::dvec3& p, uint64_t seed) {
  const glm::dvec3 fl = glm::floor(p);
  const glm::dvec3 f = p - fl;
  const glm::dvec3 w = f * f * (3.0 - 2.0 * f);
  const int64_t x = int64_t(fl.x), y = int64_t(fl.y), z = int64_t(fl.z);
  double c[2][2];
  for (int dy = 0; dy < 2; ++dy)
    for (int dz = 0; dz < 2; ++dz)
      c[dy][dz] = glm::mix(lattice(seed, x, y + dy, z + dz), lattice(seed, x + 1, y + dy, z + dz), w.x);
  const double c0 = glm::mix(c[0][0], c[1][0], w.y), c1 = glm::mix(c[0][1], c[1][1], w.y);
  return glm::mix(c0, c1, w.z);
}

double fbm(const glm::dvec3& p, uint64_t seed, int octaves) {
  double sum = 0, amp = 0.5, norm = 0, freq = 1;
  for (int i = 0; i < octaves; ++i) {
    sum += amp * valueNoise(p * freq, seed + uint64_t(i) * 7919u);
    norm += amp;
    amp *= 0.5;
    freq *= 2.03;
  }
  return sum / norm;
}

glm::dvec3 noiseVec(const glm::dvec3& p, uint64_t seed) {
  return glm::dvec3(valueNoise(p, seed), valueNoise(p, seed + 101), valueNoise(p, seed + 202)) * 2.0 - 1.0;
}

// ---- Primitives -----------------------------------------------------------------------------

/// Slab test; returns entry/exit t and the axes they happen on. Zero direction components are
/// handled explicitly (no 0 * inf).
static bool slab(const Ray& ray, const glm::dvec3& lo, const glm::dvec3& hi, double* tn, double* tf,
                 int* axis_n, int* axis_f) {
  double t0 = -std::numeric_limits<double>::infinity(), t1 = std::numeric_limits<double>::infinity();
  int a0 = 0, a1 = 0;
  for (int i = 0; i < 3; ++i) {
    if (ray.d[i] == 0.0) {
      if (ray.o[i] < lo[i] || ray.o[i] > hi[i]) return false;
      continue;
    }
    double ta = (lo[i] - ray.o[i]) * ray.inv_d[i], tb = (hi[i] - ray.o[i]) * ray.inv_d[i];
    if (ta > tb) std::swap(ta, tb);
    if (ta > t0) { t0 = ta; a0 = i; }
    if (tb < t1) { t1 = tb; a1 = i; }
  }
  if (!(t0 <= t1)) return false;
  *tn = t0; *tf = t1; *axis_n = a0; *axis_f = a1;
  return true;
}

static glm::dvec3 axisNormal(int axis, double d_component) {
  glm::dvec3 n(0.0);
  n[axis] = d_component > 0 ? -1.0 : 1.0;
  return n;
}

static bool hitBox(const Prim& p, const Ray& ray, double t_min, double t_max, Hit* hit) {
  double tn, tf;
  int an, af;
  if (!slab(ray, p.a, p.b, &tn, &tf, &an, &af) || !(tn > t_min && tn < t_max)) return false;
  hit->t = tn;
  hit->n = axisNormal(an, ray.d[an]);
  hit->part = 0;
  return true;
}

/// Both roots of a unit-direction ray against a sphere; false when it misses.
static bool sphereRoots(const glm::dvec3& c, double r, const Ray& ray, double* t0, double* t1) {
  const glm::dvec3 oc = ray.o - c;
  const double b = glm::dot(oc, ray.d), cc = glm::dot(oc, oc) - r * r;
  const double h = b * b - cc;
  if (h < 0) return false;
  const double s = std::sqrt(h);
  *t0 = -b - s; *t1 = -b + s;
  return true;
}

static bool hitSphere(const glm::dvec3& c, double r, const Ray& ray, double t_min, double t_max, Hit* hit) {
  double t0, t1;
  if (!sphereRoots(c, r, ray, &t0, &t1) || !(t0 > t_min && t0 < t_max)) return false;
  hit->t = t0;
  hit->n = (ray.o + t0 * ray.d - c) / r;
  hit->part = 0;
  return true;
}

/// The open tube between a and b (no caps).
static bool hitTube(const Prim& p, const Ray& ray, double t_min, double t_max, Hit* hit) {
  const glm::dvec3 ca = p.b - p.a, oc = ray.o - p.a;
  const double caca = glm::dot(ca, ca), card = glm::dot(ca, ray.d), caoc = glm::dot(ca, oc);
  const double A = caca - card * card;
  if (A < 1e-12 * caca) return false;
  const double B = caca * glm::dot(oc, ray.d) - caoc * card;
  const double C = caca * glm::dot(oc, oc) - caoc * caoc - p.r * p.r * caca;
  const double h = B * B - A * C;
  if (h < 0) return false;
  const double t = (-B - std::sqrt(h)) / A;
  const double y = caoc + t * card;
  if (!(t > t_min && t < t_max) || y < 0 || y > caca) return false;
  hit->t = t;
  hit->n = (oc + t * ray.d - ca * (y / caca)) / p.r;
  hit->part = 0;
  return true;
}

static bool hitDisk(const glm::dvec3& c, const glm::dvec3& axis, double r, const Ray& ray,
                    double t_min, double t_max, Hit* hit) {
  const double dn = glm::dot(ray.d, axis);
  if (std::fabs(dn) < 1e-12) return false;
  const double t = glm::dot(c - ray.o, axis) / dn;
  if (!(t > t_min && t < t_max)) return false;
  const glm::dvec3 q = ray.o + t * ray.d - c;
  if (glm::dot(q, q) > r * r) return false;
  hit->t = t;
  hit->n = dn > 0 ? -axis : axis;
  hit->part = 1;
  return true;
}

static bool hitLeafy(const Prim& p, const Ray& ray, double t_min, double t_max, Hit* hit) {
  double t[2];
  if (!sphereRoots(p.a, p.r, ray, &t[0], &t[1])) return false;
  for (int i = 0; i < 2; ++i) {
    if (!(t[i] > t_min && t[i] < t_max)) continue;
    const glm::dvec3 q = ray.o + t[i] * ray.d;
    // Holes: a clump is solid only where the noise is high, so sky shows through the leaves.
    const glm::dvec3 rel = (q - p.a) / p.r;
    const double solid = valueNoise(q * 5.3, p.var) * 0.7 + valueNoise(q * 13.1, p.var + 9) * 0.3;
    const double facing = std::fabs(glm::dot(rel, ray.d));  // 1 facing the ray, 0 at the silhouette
    if (solid < p.param + 0.3 * (1.0 - facing)) continue;
    hit->t = t[i];
    glm::dvec3 n = rel;
    if (i == 1) n = -n;
    hit->n = n;
    hit->part = i;
    return true;
  }
  return false;
}

static bool hitFacade(const Prim& p, const Facade& f, const Ray& ray, double t_min, double t_max, Hit* hit) {
  double tn, tf;
  int an, af;
  if (!slab(ray, p.a, p.b, &tn, &tf, &an, &af) || !(tn > t_min && tn < t_max)) return false;
  const glm::dvec3 n = axisNormal(an, ray.d[an]);
  hit->t = tn;
  hit->n = n;
  hit->part = 0;
  if (an != f.axis || n[an] != double(f.dir)) return true;
  const int ua = facadeUAxis(f);
  const glm::dvec3 q = ray.o + tn * ray.d;
  const OpeningRect o = facadeOpeningAt(f, q[ua], q.y);
  if (o.kind == Opening::None) return true;
  glm::dvec3 lo, hi;
  lo[f.axis] = f.dir > 0 ? f.face - o.depth : f.face;
  hi[f.axis] = f.dir > 0 ? f.face : f.face + o.depth;
  lo[ua] = o.u_lo; hi[ua] = o.u_hi;
  lo[1] = o.y_lo; hi[1] = o.y_hi;
  double t_exit = std::numeric_limits<double>::infinity();
  int exit_axis = f.axis;
  for (int i = 0; i < 3; ++i) {
    if (ray.d[i] == 0.0) continue;
    const double ti = ((ray.d[i] > 0 ? hi[i] : lo[i]) - ray.o[i]) * ray.inv_d[i];
    if (ti < t_exit) { t_exit = ti; exit_axis = i; }
  }
  if (!(t_exit < t_max)) return false;
  hit->t = std::max(t_exit, tn);
  hit->col = o.col;
  hit->row = o.row;
  if (exit_axis == f.axis) {
    hit->part = 2;
    hit->n = facadeOutward(f);
  } else {
    hit->part = 1;
    hit->n = axisNormal(exit_axis, ray.d[exit_axis]);
  }
  return true;
}

bool intersectPrim(const Prim& p, const std::vector<Facade>& facades, const Ray& ray, double t_min,
                   double t_max, Hit* hit) {
  switch (p.shape) {
    case Shape::Box: return hitBox(p, ray, t_min, t_max, hit);
    case Shape::Sphere: return hitSphere(p.a, p.r, ray, t_min, t_max, hit);
    case Shape::Leafy: return hitLeafy(p, ray, t_min, t_max, hit);
    case Shape::Facade: return hitFacade(p, facades[size_t(p.facade)], ray, t_min, t_max, hit);
    case Shape::Cylinder:
    case Shape::Capsule: {
      bool any = false;
      Hit h;
      double best = t_max;
      if (hitTube(p, ray, t_min, best, &h)) { *hit = h; best = h.t; any = true; }
      if (p.shape == Shape::Capsule) {
        if (hitSphere(p.a, p.r, ray, t_min, best, &h)) { *hit = h; best = h.t; any = true; }
        if (hitSphere(p.b, p.r, ray, t_min, best, &h)) { *hit = h; best = h.t; any = true; }
      } else {
        const glm::dvec3 axis = glm::normalize(p.b - p.a);
        if (hitDisk(p.a, axis, p.r, ray, t_min, best, &h)) { *hit = h; best = h.t; any = true; }
        if (hitDisk(p.b, axis, p.r, ray, t_min, best, &h)) { *hit = h; best = h.t; any = true; }
      }
      return any;
    }
  }
  return false;
}

void primBounds(const Prim& p, glm::dvec3* lo, glm::dvec3* hi) {
  switch (p.shape) {
    case Shape::Box:
    case Shape::Facade: *lo = p.a; *hi = p.b; return;
    case Shape::Sphere:
    case Shape::Leafy: *lo = p.a - p.r; *hi = p.a + p.r; return;
    case Shape::Cylinder:
    case Shape::Capsule: *lo = glm::min(p.a, p.b) - p.r; *hi = glm::max(p.a, p.b) + p.r; return;
  }
}

// ---- BVH ------------------------------------------------------------------------------------

void Bvh::build(const std::vector<Prim>* prims, const std::vector<Facade>* facades) {
  prims_ = prims;
  facades_ = facades;
  const int n = int(prims->size());
  std::vector<glm::dvec3> lo(static_cast<size_t>(n)), hi(static_cast<size_t>(n));
  order_.resize(size_t(n));
  for (int i = 0; i < n; ++i) {
    primBounds((*prims)[size_t(i)], &lo[size_t(i)], &hi[size_t(i)]);
    lo[size_t(i)] -= 1e-9;
    hi[size_t(i)] += 1e-9;
    order_[size_t(i)] = i;
  }
  nodes_.clear();
  nodes_.reserve(size_t(2 * n + 1));
  if (n > 0) buildNode(lo, hi, 0, n);
}

namespace {
struct Aabb {
  glm::dvec3 lo{std::numeric_limits<double>::infinity()}, hi{-std::numeric_limits<double>::infinity()};
  void grow(const glm::dvec3& l, const glm::dvec3& h) { lo = glm::min(lo, l); hi = glm::max(hi, h); }
  double area() const {
    const glm::dvec3 e = glm::max(hi - lo, glm::dvec3(0.0));
    return e.x * e.y + e.y * e.z + e.z * e.x;
  }
};
constexpr int kBins = 16;
}  // namespace

int Bvh::buildNode(std::vector<glm::dvec3>& lo, std::vector<glm::dvec3>& hi, int first, int count) {
  const int index = int(nodes_.size());
  nodes_.push_back(Node{});
  Aabb box, cbox;
  for (int i = first; i < first + count; ++i) {
    const size_t k = size_t(order_[size_t(i)]);
    box.grow(lo[k], hi[k]);
    const glm::dvec3 c = (lo[k] + hi[k]) * 0.5;
    cbox.grow(c, c);
  }
  nodes_[size_t(index)].lo = box.lo;
  nodes_[size_t(index)].hi = box.hi;
  auto leaf = [&] {
    nodes_[size_t(index)].first = first;
    nodes_[size_t(index)].count = count;
    return index;
  };
  if (count <= 2) return leaf();
  // Binned surface-area heuristic over the centroid bounds.
  double best_cost = std::numeric_limits<double>::infinity();
  int best_axis = -1, best_split = 0;
  const glm::dvec3 ext = cbox.hi - cbox.lo;
  for (int axis = 0; axis < 3; ++axis) {
    if (!(ext[axis] > 0)) continue;
    Aabb bins[kBins];
    int counts[kBins] = {};
    for (int i = first; i < first + count; ++i) {
      const size_t k = size_t(order_[size_t(i)]);
      const double c = 0.5 * (lo[k][axis] + hi[k][axis]);
      const int b = std::min(kBins - 1, int((c - cbox.lo[axis]) / ext[axis] * kBins));
      bins[b].grow(lo[k], hi[k]);
      ++counts[b];
    }
    double right_area[kBins];
    int right_count[kBins];
    Aabb acc;
    int n = 0;
    for (int b = kBins - 1; b > 0; --b) {
      acc.grow(bins[b].lo, bins[b].hi);
      n += counts[b];
      right_area[b] = acc.area();
      right_count[b] = n;
    }
    Aabb left;
    int nl = 0;
    for (int b = 1; b < kBins; ++b) {
      left.grow(bins[b - 1].lo, bins[b - 1].hi);
      nl += counts[b - 1];
      if (nl == 0 || right_count[b] == 0) continue;
      const double cost = left.area() * nl + right_area[b] * right_count[b];
      if (cost < best_cost) { best_cost = cost; best_axis = axis; best_split = b; }
    }
  }
  if (best_axis < 0 || (count <= 4 && best_cost >= box.area() * count)) return leaf();
  const int axis = best_axis;
  // Stable partition by bin (keeps the build independent of any library's partition order).
  std::vector<int> right_side;
  int half = 0;
  for (int i = first; i < first + count; ++i) {
    const int k = order_[size_t(i)];
    const double c = 0.5 * (lo[size_t(k)][axis] + hi[size_t(k)][axis]);
    if (std::min(kBins - 1, int((c - cbox.lo[axis]) / ext[axis] * kBins)) < best_split)
      order_[size_t(first + half++)] = k;
    else
      right_side.push_back(k);
  }
  std::copy(right_side.begin(), right_side.end(), order_.begin() + first + half);
  if (half == 0 || half == count) return leaf();
  const int left = buildNode(lo, hi, first, half);
  const int right = buildNode(lo, hi, first + half, count - half);
  nodes_[size_t(index)].left = left;
  nodes_[size_t(index)].right = right;
  return index;
}

/// Node test: inverse direction components are finite (see makeRay), so no NaNs arise.
static inline bool nodeHit(const glm::dvec3& lo, const glm::dvec3& hi, const Ray& ray, double t_max,
                           double* t_enter) {
  const glm::dvec3 t1 = (lo - ray.o) * ray.inv_d, t2 = (hi - ray.o) * ray.inv_d;
  const glm::dvec3 tn = glm::min(t1, t2), tf = glm::max(t1, t2);
  const double enter = std::max(std::max(tn.x, tn.y), tn.z);
  const double exit = std::min(std::min(tf.x, tf.y), std::min(tf.z, t_max));
  *t_enter = enter;
  return enter <= exit && exit >= 0;
}

bool Bvh::intersect(const Ray& ray, double t_min, double t_max, Hit* hit) const {
  if (nodes_.empty()) return false;
  struct Entry { int node; double t; };
  Entry stack[128];
  int sp = 0;
  double te;
  if (!nodeHit(nodes_[0].lo, nodes_[0].hi, ray, t_max, &te)) return false;
  stack[sp++] = {0, te};
  bool any = false;
  double best = t_max;
  Hit h;
  while (sp > 0) {
    const Entry e = stack[--sp];
    if (e.t > best) continue;
    const Node& node = nodes_[size_t(e.node)];
    if (node.left < 0) {
      for (int i = node.first; i < node.first + node.count; ++i) {
        const int k = order_[size_t(i)];
        if (intersectPrim((*prims_)[size_t(k)], *facades_, ray, t_min, best, &h)) {
          *hit = h;
          hit->prim = k;
          best = h.t;
          any = true;
        }
      }
      continue;
    }
    double tl = 0, tr = 0;
    const bool hl = nodeHit(nodes_[size_t(node.left)].lo, nodes_[size_t(node.left)].hi, ray, best, &tl);
    const bool hr = nodeHit(nodes_[size_t(node.right)].lo, nodes_[size_t(node.right)].hi, ray, best, &tr);
    if (hl && hr) {
      if (tl <= tr) {
        stack[sp++] = {node.right, tr};
        stack[sp++] = {node.left, tl};
      } else {
        stack[sp++] = {node.left, tl};
        stack[sp++] = {node.right, tr};
      }
    } else if (hl) {
      stack[sp++] = {node.left, tl};
    } else if (hr) {
      stack[sp++] = {node.right, tr};
    }
  }
  return any;
}

}  // namespace tileshade::dscene
