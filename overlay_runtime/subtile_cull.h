// overlay_runtime/subtile_cull.h — the per-subtile culling stages of one light, in order: shared
// by the frame's subtile loop and by --validate-culling, so both see the same decision.
#pragma once
#include "overlay_runtime/cull_volume.h"
#include "overlay_runtime/frame_recording.h"
#include "overlay_runtime/frame_setup.h"
#include "overlay_runtime/render_options.h"
#include "overlay_runtime/subtile_scan.h"

namespace tileshade {

/// The stencil stage of a light whose mask is `mask` (0: none): true when it removes the light
/// (full culling, no live pixel's stencil matches); else *needs_stencil says whether its kernel
/// must still test the mask per pixel.
inline bool stencilStageRemoves(uint8_t mask, CullMode cull, SubtileScan& sc, bool* needs_stencil) {
  *needs_stencil = mask != 0;
  if (cull != CullMode::Full || !*needs_stencil) return false;
  if (!sc.stencilAnyMatch(mask)) return true;
  *needs_stencil = !sc.stencilAllMatch(mask);
  return false;
}

/// The stage that removes `f` from subtile (sx, sy), or kCullStages when it is kept; for a kept
/// light, *needs_planes / *needs_stencil say whether its kernel must still test them per pixel.
/// bounds_kept: the bounds stage's verdict when already known (LightBoundsBatch: 1 kept, 0
/// removed), or -1 to test the rectangle and lightTouchesRegion here.
inline int subtileCullStage(const FrameLight& f, CullMode cull, const NormalConeTest& cone_test,
                            const uint32_t* const planes_in[TS_GBUFFER_PLANES], int sx, int sy, SubtileScan& sc,
                            bool* needs_planes, bool* needs_stencil, int bounds_kept = -1) {
  if (cull >= CullMode::Subtile) {
    const bool kept = bounds_kept >= 0 ? bounds_kept != 0
                                       : f.overlapsRect(sc.x0, sc.y0, sc.x0 + sc.width, sc.y0 + sc.height) &&
                                             lightTouchesRegion(f, sc.bounds);
    if (!kept) return kStageBounds;
  }
  *needs_planes = f.num_planes > 0;
  if (cull == CullMode::Full && *needs_planes) {
    const PlaneCoverage cov = clipPlaneCoverage(f, sc.bounds);
    if (cov == PlaneCoverage::AllOutside) return kStageClipPlanes;
    *needs_planes = cov == PlaneCoverage::Partial;
  }
  if (stencilStageRemoves(f.stencil_mask, cull, sc, needs_stencil)) return kStageStencil;
  if (cull == CullMode::Full && cone_test.enabled && !sc.back_lit &&
      lightBehindNormalCone(f, subtileCone(planes_in, sx, sy, &sc, cone_test.byte_box), sc.bounds, cone_test))
    return kStageNormalCone;
  return kCullStages;
}

}  // namespace tileshade
