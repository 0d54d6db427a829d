#pragma once
// Checks on what the ACC evaluation stage computed (captured through the capture variant of
// patch.tese), shared by the patch tests of generated assets and of the sample asset.
#include <cstddef>
#include <string>

#include "cubist/engine/asset.h"
#include "cubist/runtime/view.h"
#include "patch_capture.h"
#include "patch_mesh.h"

namespace cubist::test {

// The tessellation density that gives the captured vertex's tile level on the CPU: the face's
// resolution at that level (on an edge, the edge's resolution there, so the same level).
inline float captureDensity(const Asset& asset, const gpu::CapturedVertex& v) {
  return float(asset.displacement->tile(v.face).size >> v.level);
}

// Runs the capture on lavapipe with validation on; validation messages and a capture
// buffer that was too small are test failures.
runtime::TessCapture captureOnGpu(const Asset& asset, const runtime::PatchMesh& patches,
                                  const runtime::RenderOptions& options);

struct GpuCpuReport {
  std::size_t vertices = 0;      // distinct (face, u, v)
  std::size_t edgeVertices = 0;  // of them on a patch edge
  double maxRelativeError = 0.0;  // max |GPU - CPU| / bbox diagonal
};

// Every captured vertex against the CPU at the captured (u, v): engine's evaluate(), and on an
// edge also evaluateEdge() at the captured canonical parameter; with `displaced` (the asset
// has displacement and the capture drew it at scale 1) engine's displacedPosition() at the
// captured tile level instead. Adds failures above `tolerance` (relative to the base mesh's
// bounding-box diagonal) and for repeated (face, u, v) with differing positions.
GpuCpuReport compareWithCpu(const Asset& asset, const runtime::PatchMesh& patches,
                            const runtime::TessCapture& capture, double tolerance, bool displaced,
                            const MorphBlend* morph = nullptr);

struct WatertightReport {
  std::size_t sharedEdges = 0;        // edges with tessellated vertices from both faces
  std::size_t edgeVertexPairs = 0;    // vertex pairs compared along them
  std::size_t cornerVertices = 0;     // base vertices compared across their faces
  std::size_t mismatches = 0;         // pairs (or corners) whose positions differ in any bit
};

// Along every base edge, the vertices that the two faces' evaluation stages put there must
// be as many from each side and, in canonical order, bitwise identical; at every base vertex
// all faces around it must put the bit-identical point. With `expectedSegments` > 0 each
// side must have that many segments on every edge (a uniform level). Adds failures.
WatertightReport checkWatertight(const Asset& asset, const runtime::TessCapture& capture,
                                 uint32_t expectedSegments);

// "equal 8" / "fractional-odd screen-space 12px" etc., for traces.
std::string describe(const runtime::TessOptions& tess);

}  // namespace cubist::test
