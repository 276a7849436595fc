// scene/default_scene_internal.h — private types shared by the default-scene generator's files.
#pragma once
#include <cmath>
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "scene/lights.h"

namespace tileshade::dscene {

// ---- Deterministic randomness (no std:: distributions: their output varies by library) -------

inline uint64_t mix64(uint64_t z) {
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

/// splitmix64: tiny, fast, and the same everywhere.
struct Rng {
  uint64_t state;
  explicit Rng(uint64_t seed) : state(mix64(seed ^ 0x6A09E667F3BCC909ull)) {}
  uint64_t next() { return mix64(state += 0x9E3779B97F4A7C15ull); }
  double uniform() { return double(next() >> 11) * 0x1.0p-53; }  ///< [0, 1)
  double range(double a, double b) { return a + (b - a) * uniform(); }
  int below(int n) { return int(next() % uint64_t(n > 0 ? n : 1)); }
};

inline uint64_t hashInts(uint64_t seed, int64_t a, int64_t b = 0, int64_t c = 0) {
  uint64_t h = mix64(seed + 0x9E3779B97F4A7C15ull);
  h = mix64(h ^ uint64_t(a) * 0xD6E8FEB86659FD93ull);
  h = mix64(h ^ uint64_t(b) * 0xA0761D6478BD642Full);
  return mix64(h ^ uint64_t(c) * 0xE7037ED1A0B428DBull);
}
inline double hashUnit(uint64_t seed, int64_t a, int64_t b = 0, int64_t c = 0) {
  return double(hashInts(seed, a, b, c) >> 11) * 0x1.0p-53;
}

/// Smooth value noise in [0, 1] (trilinear over hashed lattice values, smoothstep weights).
double valueNoise(const glm::dvec3& p, uint64_t seed);
/// Sum of `octaves` value-noise octaves, normalised to about [0, 1].
double fbm(const glm::dvec3& p, uint64_t seed, int octaves);
/// Three decorrelated noises in [-1, 1] for perturbing normals.
glm::dvec3 noiseVec(const glm::dvec3& p, uint64_t seed);

// ---- Geometry ------------------------------------------------------------------------------

enum class Shape : uint8_t { Box, Sphere, Cylinder, Capsule, Facade, Leafy };

/// What a surface is made of; default_scene_surface.cpp turns it into G-buffer fields.
enum class Surf : uint8_t {
  Cobble, Sidewalk, Curb, Plaster, Brick, Stone, Roof, Door, SignPanel, Neon, Metal, DarkMetal,
  Shade, Awning, Skin, Cloth, Leather, Hair, Foliage, Bark, Bulb, Wood
};

/// Stencil bits by geometry class, so masked lights can target them.
constexpr uint8_t kStencilCharacter = 1u << 0;
constexpr uint8_t kStencilFacade = 1u << 1;
constexpr uint8_t kStencilGround = 1u << 2;
constexpr uint8_t kStencilFoliage = 1u << 3;
constexpr uint8_t kStencilProp = 1u << 4;
constexpr uint8_t kStencilSign = 1u << 5;

struct Prim {
  Shape shape = Shape::Box;
  Surf surf = Surf::Stone;
  uint8_t stencil = 0;
  int facade = -1;              ///< Shape::Facade: index into Layout::facades
  glm::dvec3 a{0.0}, b{0.0};    ///< box: min/max; sphere: a = centre; cylinder/capsule: axis a->b
  double r = 0.0;               ///< sphere/cylinder/capsule radius; Leafy: hole density
  glm::dvec3 color{0.5};        ///< linear base albedo
  uint32_t var = 0;             ///< per-object variation seed
  double param = 0.0;           ///< emissive strength, translucent thickness, ...
};

/// Kinds of facade opening (recessed cavities in a Facade box's street face).
enum class Opening : uint8_t { None, Window, Shop, Door };
/// What fills the back of an opening.
enum class Pane : uint8_t { DarkGlass, LitWindow, Curtain, ShopLit, DoorWood };

/// A building block whose street face (one side of its box) has a grid of recessed openings.
struct Facade {
  int axis = 0;    ///< 0: street face is perpendicular to x; 2: perpendicular to z
  int dir = 1;     ///< +1: street face at box max, outward +axis; -1: at box min, outward -axis
  double face = 0; ///< coordinate of the street face along axis
  double u0 = 0, u1 = 0;  ///< extent along the face (z for axis 0, x for axis 2)
  double height = 10, ground_h = 4, floor_h = 3.2;
  int floors = 2, cols = 3;
  double col_start = 0, spacing = 2.6, win_w = 1.1, win_h = 1.6, sill = 0.9;
  int door_every = 3, door_offset = 1;
  double lit_fraction = 0.4;
  uint64_t seed = 0;
  Surf wall = Surf::Plaster;
  glm::dvec3 wall_color{0.4};
};

/// An opening's rectangle in facade coordinates (u along the face, y up) and its recess depth.
struct OpeningRect {
  Opening kind = Opening::None;
  int col = 0, row = 0;
  double u_lo = 0, u_hi = 0, y_lo = 0, y_hi = 0, depth = 0;
};

int facadeUAxis(const Facade& f);
/// The opening at (u, y) on the face, or kind None.
OpeningRect facadeOpeningAt(const Facade& f, double u, double y);
/// The opening of cell (col, row): row 0 is the ground floor (shop or door), rows >= 1 windows.
OpeningRect facadeOpening(const Facade& f, int col, int row);
Pane openingPane(const Facade& f, const OpeningRect& o);
glm::dvec3 facadeOutward(const Facade& f);
/// World point at facade coordinates: u along the face, height y, w outward from the face.
glm::dvec3 facePoint(const Facade& f, double u, double y, double w);
/// Plane (a, b, c, d) that keeps points no deeper than `depth` behind the face.
glm::dvec4 facadeClipPlane(const Facade& f, double depth);

struct Hit {
  double t = 0;
  glm::dvec3 n{0.0, 1.0, 0.0};  ///< geometric normal facing the ray
  int prim = -1;
  int part = 0;                 ///< Facade: 0 wall, 1 recess side, 2 back pane
  int col = 0, row = 0;         ///< Facade opening cell
};

struct Ray {
  glm::dvec3 o, d, inv_d;  ///< inv_d: 1 / d, or a huge finite value where d is 0 (no NaN in slabs)
};
inline Ray makeRay(const glm::dvec3& o, const glm::dvec3& d) {
  Ray r{o, d, glm::dvec3(0.0)};
  for (int i = 0; i < 3; ++i) r.inv_d[i] = d[i] != 0.0 ? 1.0 / d[i] : 1e300;
  return r;
}

/// Bounding-volume hierarchy over the primitives (median split, deterministic).
class Bvh {
 public:
  void build(const std::vector<Prim>* prims, const std::vector<Facade>* facades);
  /// Nearest hit with t in (t_min, t_max); returns false on a miss.
  bool intersect(const Ray& ray, double t_min, double t_max, Hit* hit) const;

 private:
  struct Node {
    glm::dvec3 lo, hi;
    int left = -1, right = -1;  ///< children, or -1 for a leaf
    int first = 0, count = 0;   ///< leaf: range in order_
  };
  int buildNode(std::vector<glm::dvec3>& lo, std::vector<glm::dvec3>& hi, int first, int count);
  const std::vector<Prim>* prims_ = nullptr;
  const std::vector<Facade>* facades_ = nullptr;
  std::vector<Node> nodes_;
  std::vector<int> order_;
};

bool intersectPrim(const Prim& p, const std::vector<Facade>& facades, const Ray& ray,
                   double t_min, double t_max, Hit* hit);
void primBounds(const Prim& p, glm::dvec3* lo, glm::dvec3* hi);

// ---- Layout: the scene's objects, shared by geometry and light placement --------------------

struct Lamp { glm::dvec3 head; glm::dvec3 base; bool globe; };
struct NeonSeg { glm::dvec3 a, b; glm::dvec3 color; };
struct StringRun { glm::dvec3 a, b; double sag; int bulbs; };
struct Character { glm::dvec3 feet; double height; double facing; };
struct Tree { glm::dvec3 base; double canopy_y, canopy_r; };
struct Decor {  ///< a small fixed light anchor (door lamp, uplight, sign wash, fairy light)
  LightType type; glm::dvec3 pos, dir; glm::dvec3 color; double intensity, radius;
  int clip_facade = -1;  ///< -1: no clip; else clip at this facade's face
  uint8_t stencil_mask = 0;
};

struct Layout {
  double street_half = 5.0;   ///< cobbles for |x| < street_half
  double face_half = 7.0;     ///< nominal facade |x|
  double z_near = 20, z_far = -150;
  double court_z0 = -27, court_z1 = -12, court_x = -19;  ///< courtyard gap on the left
  std::vector<Facade> facades;
  std::vector<Lamp> lamps;
  std::vector<NeonSeg> neons;
  std::vector<StringRun> strings;
  std::vector<Character> characters;
  std::vector<Tree> trees;
  std::vector<Decor> decor;
  std::vector<Prim> prims;
  /// The street-side wall at z on the left (side < 0) or right: its face |x| and roof height.
  void sideWall(int side, double z, double* face_abs_x, double* height) const;
};

/// Builds buildings, props and their primitives for a seed.
Layout buildLayout(uint64_t seed);
void addBuildings(Layout* L, Rng& rng);
void addProps(Layout* L, Rng& rng);
glm::dvec3 stringPoint(const StringRun& s, double t);

// ---- Surfaces: a hit becomes G-buffer words ----------------------------------------------

struct PixelWords { uint32_t gb0, gb1, gb2, gb3, z; };
struct ShadeContext {
  const Layout* layout;
  const Bvh* bvh;
  uint64_t seed;
  double irradiance_scale;
};
/// Fills gb0..gb3 and the stencil byte of z (depth is added by the caller).
PixelWords shadeHit(const ShadeContext& ctx, const Ray& ray, const Hit& hit);

// ---- Lights ---------------------------------------------------------------------------------

/// Exactly max(num_lights, 0) lights clustered on the layout; `eye` places the rim lights.
LightList placeLights(const Layout& layout, int num_lights, uint64_t seed, const glm::dvec3& eye);

}  // namespace tileshade::dscene
