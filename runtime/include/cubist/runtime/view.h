#pragma once
// cubist-view's entry points, free of Vulkan and GLFW types so callers (the executable,
// tests) stay light. Vulkan failures throw cubist::vk::VulkanError (a std::runtime_error);
// user errors (a bad --device, an unusable asset) throw cubist::InputError.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

namespace cubist {
struct Asset;
}

namespace cubist::runtime {

// Patches: one colour per polycube square. Irregular: per base face by its number of
// extraordinary corners (valence != 4), as the paper's Fig. 12a. Normals: the unit normal.
// Angle, Area, Distance: the asset's heat maps (chunk HEAT) on fixed colour scales
// (shaders/include/cubist/shaders/heat_scale.h, docs/design/heat-maps.md).
// Paint: the asset's painted colour (chunk PANT) over the shaded surface.
enum class ColorMode { Shaded, Patches, Irregular, Normals, Angle, Area, Distance, Paint };
inline constexpr int kColorModes = 8;
inline bool isHeatColor(ColorMode mode) {
  return mode == ColorMode::Angle || mode == ColorMode::Area || mode == ColorMode::Distance;
}
// Colourings read from the asset's texels, which only the tessellated ACC surface carries.
inline bool isTexelColor(ColorMode mode) { return isHeatColor(mode) || mode == ColorMode::Paint; }

// The legend of a heat colouring: the fixed scale's ends and ticks, in the quantity the labels
// show (angle distortion; area ratio; distance as a share of the input's bounding-box
// diagonal), and the range of the asset's stored level-0 texels in the same quantity.
struct HeatLegend {
  std::string measure;   // "angle", "area", "distance"
  std::string scale;     // "viridis" or "RdBu" (diverging)
  std::string quantity;
  double low = 0.0, high = 0.0;
  struct Tick {
    double value;
    std::string label;
  };
  std::vector<Tick> ticks;
  double assetLowest = 0.0, assetLargest = 0.0;

  // One JSON object on one line (no newline).
  void writeJson(std::ostream& out) const;
};
// Throws InputError when the asset has no heat maps (baked before them): bake it again.
HeatLegend heatLegend(const Asset& asset, ColorMode mode);

// One morph target to blend (--morph NAME=W): the target's name in the asset and its weight.
struct MorphWeight {
  std::string name;
  float weight = 0.0f;
};

// How the tessellator spaces an edge's vertices for a level (Vulkan's equal_spacing or
// fractional_odd_spacing).
enum class TessSpacing { FractionalOdd, Equal };

struct TessOptions {
  // A uniform level on every edge (1..64); without it each edge's level comes from its
  // screen-space length over pixelsPerSegment.
  std::optional<float> uniformLevel;
  float pixelsPerSegment = 12.0f;
  TessSpacing spacing = TessSpacing::FractionalOdd;
  // Give level 0 to patches outside the view or facing wholly away (by the asset's patch
  // bounds; not while morph targets are blended, whose bounds the asset does not hold).
  bool cull = true;
  // With screen-space levels: when no patch in view asks for more than 1, 2 or 4 segments an
  // edge, draw the surface tessellated on the CPU at that uniform level instead (built once,
  // kept on the device; not with morph targets, a displacement scale other than 1 or the
  // wireframe). A tessellator's cost per patch dwarfs a few triangles.
  bool uniformFarField = true;
  // Evaluated vertices one draw call may emit (estimated from the levels); see the notes
  // in patch_mesh.h for why draws are split.
  uint32_t vertexBudget = 4096;
};

struct RenderOptions {
  uint32_t width = 512;
  uint32_t height = 512;
  // Orbit camera around the centre of the asset's bounding sphere, Y up. Azimuth 0 looks
  // down -Z; positive elevation looks from above. Without a distance, the sphere is framed.
  float azimuthDegrees = 35.0f;
  float elevationDegrees = 25.0f;
  std::optional<float> distance;
  // With the ACC surface: the tessellated triangles' edges; with `base`: the quads' edges.
  bool wireframe = false;
  ColorMode color = ColorMode::Shaded;
  // Draw the flat base quads instead of the tessellated ACC surface.
  bool base = false;
  TessOptions tess;
  // The asset's displacement on the ACC surface, when it has one: the surface is
  // p + scale * d (vector mode) or p + scale * h * n (normal mode).
  bool displacement = true;
  float displacementScale = 1.0f;
  // Up to four of the asset's morph targets: the displacement becomes
  // (1 - sum w) D + sum w_i B_i (with vector displacement).
  std::vector<MorphWeight> morph;
};

// Warnings and errors from VK_LAYER_KHRONOS_validation (and the loader), as one line each.
struct ValidationLog {
  std::vector<std::string> messages;
};

struct GpuOptions {
  // Empty: prefer a discrete, then integrated GPU with Vulkan 1.2, else a CPU device.
  // Digits: that index from --list-devices. Otherwise: a case-insensitive name substring.
  std::string device;
  bool validation = false;
  // Where validation messages go; must outlive the call. Required when validation is on.
  ValidationLog* log = nullptr;
};

// Pixels as stored in an sRGB PNG: RGBA8, rows top to bottom.
struct RgbaImage {
  uint32_t width = 0;
  uint32_t height = 0;
  std::vector<uint8_t> pixels;
};

// What a frame drew: the asset's patches, those culled, and what the device counted.
struct FrameStats {
  uint32_t regularPatches = 0;
  uint32_t gregoryPatches = 0;
  uint32_t patchesCulled = 0;  // as the CPU repeats the control stage's test
  uint32_t drawCalls = 0;
  // From the device's pipeline statistics (deviceCounts false where it has none): patches
  // into the control stage, vertices the evaluation stage ran, triangles that reached
  // clipping (the base mesh's triangles with --base; with --wireframe also the wireframe
  // pass's primitives).
  bool deviceCounts = false;
  uint64_t controlPatches = 0;
  uint64_t evaluatedVertices = 0;
  uint64_t triangles = 0;
  uint64_t deviceBytes = 0;  // of the drawn surface's buffers (with the uniform surfaces built)
  uint32_t farFieldLevel = 0;  // the uniform surface's level when it was drawn instead (0: not)
  double frameSeconds = 0.0;  // the window: the mean of the last 30 frames; headless: 0
  std::optional<HeatLegend> legend;  // with a heat colouring

  uint32_t patchesDrawn() const { return regularPatches + gregoryPatches - patchesCulled; }
  // Of all the asset's patches, the Regular ones (faces whose four corners have valence 4).
  double regularShare() const {
    const uint32_t all = regularPatches + gregoryPatches;
    return all == 0 ? 0.0 : double(regularPatches) / double(all);
  }
  // One JSON object on one line.
  void writeJson(std::ostream& out) const;
};

// `stats`, when given, receives what the frame drew.
RgbaImage renderOffscreen(const Asset& asset, const RenderOptions& options, const GpuOptions& gpu,
                          FrameStats* stats = nullptr);

// Throws InputError naming `path` if it cannot be written.
void writePng(const std::filesystem::path& path, const RgbaImage& image);

struct WindowOptions {
  // The statistics overlay (FrameStats, the tessellation and culling) at the start; S toggles it.
  bool statistics = true;
  // For tests: close after this many presented frames.
  std::optional<uint64_t> frameLimit;
  // For tests, with frameLimit: the last presented frame, as the swapchain image holds it
  // (overlay included), into this PNG.
  std::optional<std::filesystem::path> screenshot;
};

// Opens a window and draws until it is closed (or after `window.frameLimit` presented frames).
void runWindow(const Asset& asset, const RenderOptions& options, const GpuOptions& gpu, const WindowOptions& window);

// One line per Vulkan physical device: index, name, type, API version; '*' marks the one
// that the default selection picks.
void listDevices(std::ostream& out, const GpuOptions& gpu);

struct BenchOptions {
  uint32_t width = 1280;
  uint32_t height = 720;
  std::vector<uint32_t> levels = {4, 8, 16, 32};
  uint32_t warmupFrames = 3;  // the first frames compile shaders (lavapipe: at the first draw)
  uint32_t timedFrames = 15;  // fence-timed, one at a time; the median is reported
  float azimuthDegrees = 35.0f;
  float elevationDegrees = 25.0f;
  uint32_t vertexBudget = TessOptions{}.vertexBudget;
};

// Renders the asset offscreen at each uniform level (equal spacing, so the triangle counts
// are exactly 2 N^2 per face) three ways: the ACC pipelines, the same patches through a bare
// bilinear evaluation stage, and the same triangles pre-tessellated on the CPU as a plain
// indexed mesh. Prints a Markdown table (fps, triangle rate, device memory) to `out`.
void runBenchmark(const Asset& asset, const BenchOptions& options, const GpuOptions& gpu, std::ostream& out);

struct SceneBenchOptions {
  // What cubist-mesh-reference --write-levels wrote for the asset's input mesh.
  std::filesystem::path reference;
  uint32_t width = 1280;
  uint32_t height = 720;
  // The input mesh's bounding sphere spans these shares of the frame height.
  std::vector<double> heightShares = {1.0, 0.3, 0.1};
  // The LOD chain's screen-space error bound: its level's Hausdorff distance to the input
  // mesh, projected at the model's centre, stays within this many pixels.
  double lodTauPixels = 1.0;
  uint32_t warmupFrames = 3;
  uint32_t timedFrames = 15;
  // When set, each distance's three compared frames go there as PNG (cubist-100.png,
  // mesh-100.png, lod-100.png for 100% of the height, ...), to see what the numbers measure.
  std::optional<std::filesystem::path> imagesDir;
};

// The asset as the view draws it (`render`'s camera angles, adaptive tessellation, spacing and
// displacement) against its own input mesh drawn whole and through a meshoptimizer LOD
// chain, at each camera distance, in one interleaved timing loop per distance; with the
// triangles each draws, their device memory, and each frame's difference from the whole
// mesh's. Prints a Markdown table to `out`. Throws InputError when the reference is not of the
// asset's input mesh, or the two are not in the same coordinates.
void runSceneBenchmark(const Asset& asset, const std::string& assetName, const RenderOptions& render,
                       const SceneBenchOptions& options, const GpuOptions& gpu, std::ostream& out);

}  // namespace cubist::runtime
