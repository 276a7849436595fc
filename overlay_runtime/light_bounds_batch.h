// overlay_runtime/light_bounds_batch.h — the tile (from its bin) and subtile bounds stages eight
// lights at a time: lightTouchesRegion's rectangle and sphere tests in AVX2 lanes, same decisions.
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

#include "overlay_runtime/cull_volume.h"
#include "overlay_runtime/frame_setup.h"

namespace tileshade {

/// The inputs of the bounds stage for a tile's light list, as structure of arrays (built once
/// per tile, tested once per subtile). For each light, `touches` gives exactly
/// `f.overlapsRect(rect) && lightTouchesRegion(f, region)`:
/// - point lights are decided in the lanes: the screen rectangle, then sphereOutside (region
///   planes, Arvo, the closest-point axis), with the scalar code's operations in its order
///   (no contraction, std::max / glm::max operand order), so each lane rounds as the scalar does;
/// - spot lights: the lanes' sphere test may reject; a survivor goes on to spotConeTouchesRegion
///   (the cone tests of lightTouchesRegion);
/// - lines, lights with a non-finite culling input, and every light of a non-finite region go
///   to lightTouchesRegion.
/// Test `cull: the batched bounds stage keeps exactly the lights lightTouchesRegion keeps`.
class LightBoundsBatch {
 public:
  /// One light's inputs as a lane holds them (32 bytes: TileLightBins keeps one per frame light).
  struct Input {
    float cx, cy, cz, rad;       ///< the sphere the lanes test (0 where the lanes decide nothing)
    int32_t rx0, ry0, rx1, ry1;  ///< FrameLight's screen rectangle
    bool operator==(const Input&) const = default;
  };
  /// How the bounds stage decides a light: in the lanes alone (point lights), the lanes' sphere
  /// then the scalar cone (spot lights), or lightTouchesRegion (lines, non-finite inputs).
  enum Kind : int8_t { kDecidedInLanes = 0, kLanesThenScalar = 1, kScalar = 2 };
  /// What the subtile stage asks of a light before its later stages (TileLightBins keeps one per
  /// frame light beside its Input): so a light without clip planes (with or without a stencil
  /// mask) is decided without a read of its FrameLight where the subtile's normal cone cannot cull.
  struct Traits {
    int8_t kind = kScalar;     ///< how the bounds stage decides it
    uint8_t stencil_mask = 0;  ///< FrameLight::stencil_mask
    uint8_t flags = 0;         ///< kHasClipPlanes | kDiffuseOnly
    bool operator==(const Traits&) const = default;
  };
  static constexpr uint8_t kHasClipPlanes = 1, kDiffuseOnly = 2;
  /// A light's lane inputs and traits: what assign() reads of it.
  static Traits inputOf(const FrameLight& f, Input* in);
  /// Takes the culling inputs of lights[0, n) (kept by pointer: they must outlive the batch).
  void assign(const FrameLight* const* lights, size_t n);
  /// The same batch as assign() of the lights by_index[index[i]], i < n, from their inputs and
  /// traits precomputed once per frame (inputOf; indexed like by_index), not from the FrameLights.
  void assignGathered(const Input* inputs, const Traits* traits, const FrameLight* const* by_index,
                      const uint32_t* index, size_t n);
  /// Keeps only the lights whose keep[i] is non-zero, in order, now held as kept[0, count): the
  /// tile cull's survivors from the bin's batch, without reading their FrameLights again.
  void compact(const uint8_t* keep, const FrameLight* const* kept);
  /// Room for `n` lights, so assign() allocates nothing during a frame.
  void reserve(size_t n);
  /// keep[i - begin] = 1 when lights[i] passes the bounds stage of the region (pixel rectangle
  /// [x0, x1) x [y0, y1)), else 0, for i in [begin, end).
  void touches(const RegionBounds& region, int x0, int y0, int x1, int y1, size_t begin, size_t end,
               uint8_t* keep) const;
  size_t size() const { return n_; }
  /// assignGathered and compact eight lanes at a time (an 8x8 transpose of the Inputs, a permute
  /// per array) rather than one field at a time: RenderOptions::transposed_gather. The same lanes.
  bool transposed_gather = true;
  /// The batch's lights in order (assign's pointers, or assignGathered's looked up).
  const FrameLight* const* lights() const { return lights_; }
  /// Light i's traits (i < size()).
  const Traits& traits(size_t i) const { return traits_[i]; }
  /// Light i's lane inputs as the lanes hold them (i < size()).
  Input lane(size_t i) const { return Input{cx_[i], cy_[i], cz_[i], rad_[i], rx0_[i], ry0_[i], rx1_[i], ry1_[i]}; }

 private:
  void resizePadded(size_t n);  ///< n lanes and the padding after them
  void setLane(size_t i, const Input& in, const Traits& t) {
    cx_[i] = in.cx, cy_[i] = in.cy, cz_[i] = in.cz, rad_[i] = in.rad;
    rx0_[i] = in.rx0, ry0_[i] = in.ry0, rx1_[i] = in.rx1, ry1_[i] = in.ry1, traits_[i] = t;
  }
  const FrameLight* const* lights_ = nullptr;
  size_t n_ = 0;
  std::vector<const FrameLight*> gathered_;  ///< assignGathered's lights (lights_ points here)
  // Padded to a multiple of 8: padding lanes are kScalar and never read back.
  std::vector<float> cx_, cy_, cz_, rad_;
  std::vector<int32_t> rx0_, ry0_, rx1_, ry1_;
  std::vector<Traits> traits_;
};

}  // namespace tileshade
