// include/tileshade/light.h — one light of a frame, in world space (docs/formats.md, "Lights").
#pragma once
#include <cstdint>

namespace tileshade::api {

enum class LightType : uint8_t { Point = 0, Spot = 1, Line = 2 };

/// The same fields, ranges and meaning as one object of a lights JSON file. Renderer::render()
/// checks every light and refuses the frame, naming the light and the field, when one is out of
/// range (non-finite values included).
struct Light {
  LightType type = LightType::Point;
  double position[3] = {0, 0, 0};      ///< point and spot: position; line: start (|x| <= 1e9)
  double end[3] = {0, 0, 0};           ///< line: end (ignored otherwise)
  double direction[3] = {0, 0, -1};    ///< spot: axis, any non-zero length (normalised by the renderer)
  double inner_angle_deg = 0;          ///< spot: half-angle where the falloff starts, 0..180
  double outer_angle_deg = 0;          ///< spot: half-angle where the light reaches zero, 0..180
  double color[3] = {1, 1, 1};         ///< 0..1e8 each
  double intensity = 1;                ///< 0..1e8
  double radius = 1;                   ///< influence radius, 0..1e6: nothing is lit at or beyond it
  bool diffuse_only = false;
  int num_clip_planes = 0;             ///< 0..4
  double clip_planes[4][4] = {};       ///< (a, b, c, d): lit where a x + b y + c z + d >= 0; (a, b, c) != 0
  uint8_t stencil_mask = 0;            ///< 0: no masking; else lit where (stencil & mask) != 0
};

}  // namespace tileshade::api
