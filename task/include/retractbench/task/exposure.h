#pragma once
// Tumour exposure for the task: the raster metric of render/ on the backend's current fat.
#include "retractbench/render/exposure.h"
#include "retractbench/render/renderer.h"
#include "retractbench/task/retraction_task.h"

namespace rb {

// An ExposureFunction measuring TE with `renderer` (which must outlive the task using it).
inline ExposureFunction RasterExposure(Renderer& renderer) {
  return [&renderer](const Scene&, const TissueBackend& tissue) {
    return MeasureExposure(renderer, FatSurfaceOf(tissue)).te;
  };
}

}  // namespace rb
