// scene_import/model_validation.h — the bad-input rules every loaded model must pass.
#pragma once
#include <string>

#include "scene_import/model.h"

namespace tileshade::import {

/// Largest accepted |coordinate| of a vertex after transforms (model units).
constexpr double kMaxModelCoordinate = 1.0e7;
/// Most triangles accepted (after triangulation).
constexpr size_t kMaxModelTriangles = size_t(50) * 1000 * 1000;
/// A model is rejected when more than this fraction of its triangles are degenerate.
constexpr double kMaxDegenerateFraction = 0.01;

/// Checks finiteness, coordinate range, triangle count and degeneracy, drops the (few) degenerate
/// triangles with a warning, and computes the bounds. Errors read "<path>: <problem>".
bool validateModel(Model* model, std::string* err);

}  // namespace tileshade::import
