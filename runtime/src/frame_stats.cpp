#include <ostream>

#include "cubist/runtime/view.h"

namespace cubist::runtime {

void FrameStats::writeJson(std::ostream& out) const {
  out << "{\"regular_patches\": " << regularPatches << ", \"gregory_patches\": " << gregoryPatches
      << ", \"regular_share\": " << regularShare()
      << ", \"patches_culled\": " << patchesCulled << ", \"patches_drawn\": " << patchesDrawn()
      << ", \"draw_calls\": " << drawCalls << ", \"far_field_level\": " << farFieldLevel << ", \"device_counts\": " << (deviceCounts ? "true" : "false");
  if (deviceCounts)
    out << ", \"control_patches\": " << controlPatches << ", \"evaluated_vertices\": " << evaluatedVertices
        << ", \"triangles\": " << triangles;
  out << ", \"device_bytes\": " << deviceBytes << ", \"frame_seconds\": " << frameSeconds;
  if (legend) {
    out << ", \"legend\": ";
    legend->writeJson(out);
  }
  out << "}\n";
}

}  // namespace cubist::runtime
