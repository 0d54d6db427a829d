// cubist-view --bench-scene: the asset as the view draws it, against what a game ships today
// (its input mesh whole, or a meshoptimizer LOD chain of it), at several camera distances;
// frame rates in one interleaved loop per distance, triangles from a pipeline statistics
// query, device memory, and each frame's difference from the whole mesh's (see view.h,
// runSceneBenchmark).
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <functional>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "camera.h"
#include "cubist/engine/asset.h"
#include "cubist/engine/displacement_sampling.h"
#include "cubist/engine/error.h"
#include "cubist/shaders/embedded.h"
#include "draw_mesh.h"
#include "frame_timing.h"
#include "image_difference.h"
#include "offscreen.h"
#include "patch_mesh.h"
#include "patch_renderer.h"
#include "reference_mesh.h"
#include "scene_renderer.h"

namespace cubist::runtime {
namespace {

// What the mesh variants draw per vertex: what a game keeps (position and normal, 24 bytes).
struct MeshVertex {
  glm::vec3 position;
  glm::vec3 normal;
};

// One indexed triangle mesh on the device; 16-bit indices where the vertices allow, as
// cubist-mesh-reference's byte counts assume.
struct MeshDraw {
  vk::Buffer vertices;
  vk::Buffer indices;
  VkIndexType indexType = VK_INDEX_TYPE_UINT32;
  uint32_t indexCount = 0;
  VkDeviceSize bytes() const { return vertices.allocated + indices.allocated; }
};

template <typename Range>
std::span<const std::byte> bytesOf(const Range& v) {
  return std::as_bytes(std::span(v));
}

MeshDraw uploadMesh(const vk::Device& device, const IndexedMesh& mesh) {
  const std::vector<glm::vec3> normals = vertexNormals(mesh);
  std::vector<MeshVertex> vertices(mesh.positions.size());
  for (std::size_t v = 0; v < vertices.size(); ++v) vertices[v] = {mesh.positions[v], normals[v]};
  MeshDraw draw;
  draw.vertices = vk::createDeviceBuffer(device, bytesOf(vertices), VK_BUFFER_USAGE_VERTEX_BUFFER_BIT);
  draw.indexCount = static_cast<uint32_t>(mesh.indices.size());
  if (mesh.positions.size() <= 65536) {
    const std::vector<uint16_t> narrow(mesh.indices.begin(), mesh.indices.end());
    draw.indices = vk::createDeviceBuffer(device, bytesOf(narrow), VK_BUFFER_USAGE_INDEX_BUFFER_BIT);
    draw.indexType = VK_INDEX_TYPE_UINT16;
  } else {
    draw.indices = vk::createDeviceBuffer(device, bytesOf(mesh.indices), VK_BUFFER_USAGE_INDEX_BUFFER_BIT);
  }
  return draw;
}

// The base surface pass (base.vert/base.frag, the `mesh` variant's shading) fed from
// MeshVertex. The pass also takes a patch id and an irregular-corner count, which shaded
// colour ignores: they come from a one-element per-instance buffer, so the vertices stay what
// a game would keep. No depth bias: there is no wire overlay to win against.
vk::PipelineDesc meshDesc() {
  vk::PipelineDesc desc = vk::baseSurfaceDesc(CUBIST_COLOR_SHADED);
  desc.bindings = {{0, sizeof(MeshVertex), VK_VERTEX_INPUT_RATE_VERTEX},
                   {1, 2 * sizeof(uint32_t), VK_VERTEX_INPUT_RATE_INSTANCE}};
  desc.attributes = {
      {CUBIST_ATTRIB_POSITION, 0, VK_FORMAT_R32G32B32_SFLOAT, offsetof(MeshVertex, position)},
      {CUBIST_ATTRIB_NORMAL, 0, VK_FORMAT_R32G32B32_SFLOAT, offsetof(MeshVertex, normal)},
      {CUBIST_ATTRIB_PATCH, 1, VK_FORMAT_R32_UINT, 0},
      {CUBIST_ATTRIB_IRREGULAR, 1, VK_FORMAT_R32_UINT, sizeof(uint32_t)},
  };
  desc.depthBias.reset();
  return desc;
}

using vk::DrawFn;
using vk::median;
using vk::setViewport;
using vk::timeFrame;

// A frame drawn once, untimed: its pixels, and the primitives that reached the clipper
// (VK_QUERY_PIPELINE_STATISTIC_CLIPPING_INVOCATIONS_BIT: every triangle the pipeline emitted,
// after tessellation and before clipping and back-face culling), where the device counts them.
struct Snapshot {
  RgbaImage image;
  std::optional<uint64_t> triangles;
};

Snapshot snapshot(const vk::Device& device, const vk::OffscreenTarget& target, const vk::PipelineStatistics* counter,
                  const DrawFn& draw) {
  const std::optional<vk::DrawnCounts> counts = vk::countedFrame(device, target, counter, draw, true);
  return Snapshot{target.pixels(), counts ? std::optional<uint64_t>(counts->triangles) : std::nullopt};
}

// The bake puts the displaced surface in the input mesh's own coordinates (the displacement
// is taken to M's points; the asset records no transform). This checks it rather than
// trusting it: the displaced surface sampled on a 9 x 9 grid per face against the input's
// bounding box, their largest corner difference as a share of the input's diagonal.
double boxMismatch(const Asset& asset, const PatchMesh& patches, const IndexedMesh& input) {
  glm::vec3 lo(INFINITY), hi(-INFINITY);
  constexpr int kSamples = 9;
  const uint32_t faces = static_cast<uint32_t>(patches.acc.patches.size());
  for (uint32_t face = 0; face < faces; ++face)
    for (int j = 0; j < kSamples; ++j)
      for (int i = 0; i < kSamples; ++i) {
        const float u = float(i) / float(kSamples - 1), v = float(j) / float(kSamples - 1);
        // The finest tile level (the density of a level-64 edge): the surface closest to M.
        const glm::vec3 p = asset.displacement ? displacedPosition(asset, patches.acc, face, u, v, 64.0f)
                                               : evaluate(patches.acc, face, u, v).position;
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
      }
  glm::vec3 inputLo(INFINITY), inputHi(-INFINITY);
  for (const glm::vec3& p : input.positions) {
    inputLo = glm::min(inputLo, p);
    inputHi = glm::max(inputHi, p);
  }
  const glm::vec3 corners = glm::max(glm::abs(lo - inputLo), glm::abs(hi - inputHi));
  return double(std::max({corners.x, corners.y, corners.z})) / double(glm::length(inputHi - inputLo));
}

// A displaced surface whose box is off by more than this share of the diagonal is not the
// input mesh in its coordinates: the bake's own distance to M is well under 1% (bench tables),
// and 9 x 9 samples per face miss extremes by far less than a face.
constexpr double kBoxTolerance = 0.03;

// The input mesh's content hash the asset records (META inputs.mesh, written by cubist-bake).
std::string assetMeshHash(const Asset& asset) {
  const nlohmann::json meta = nlohmann::json::parse(asset.metadataJson, nullptr, false);
  if (meta.is_object() && meta.contains("inputs") && meta["inputs"].is_object() && meta["inputs"].contains("mesh") &&
      meta["inputs"]["mesh"].is_string())
    return meta["inputs"]["mesh"].get<std::string>();
  return "";
}

// The Cubist draw's own account of itself. The "patches drawn" cell: PatchDrawStats has no
// count of patches drawn after culling yet, so the estimated evaluated vertices stand here;
// print PatchDrawStats::patchesDrawn in this cell (and rename the column) once it exists.
constexpr const char* kCubistDrawColumn = "Cubist patches drawn / culled (or the uniform far field)";
std::string cubistDrawCell(const vk::PatchDrawStats& stats) {
  if (stats.farFieldLevel > 0) return "uniform surface, level " + std::to_string(stats.farFieldLevel);
  return std::to_string(stats.patches - stats.patchesCulled) + " / " + std::to_string(stats.patchesCulled);
}

std::string count(std::optional<uint64_t> n) { return n ? std::to_string(*n) : std::string("n/a"); }

std::string kib(VkDeviceSize bytes) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.0f", static_cast<double>(bytes) / 1024.0);
  return text;
}

std::string differenceCell(const ImageDifference& d) {
  char text[96];
  std::snprintf(text, sizeof(text), "%.2f / %.2f%% of %llu", d.meanAbsolute, 100.0 * d.overThresholdShare,
                static_cast<unsigned long long>(d.covered));
  return text;
}

// A level's share of the input's triangles as asked of meshoptimizer: 1, 1/2, 1/4, ...
std::string ratioText(double ratio) {
  if (ratio >= 1.0) return "1";
  return "1/" + std::to_string(static_cast<long long>(std::llround(1.0 / ratio)));
}

std::string fixed(double v, int digits) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.*f", digits, v);
  return text;
}

// What the benchmark reads, every refusal checked before Vulkan starts.
struct SceneInputs {
  ReferenceLevels reference;
  std::string recorded;  // the asset's input mesh hash
  IndexedMesh input;
  std::vector<IndexedMesh> levels;
  PatchMesh patches;
  double mismatch = 0.0;
  DrawMesh framing;  // the input mesh's bounding-box centre and its bounding sphere about it
};

SceneInputs readSceneInputs(const Asset& asset, const std::string& assetName, const RenderOptions& render,
                            const SceneBenchOptions& options) {
  if (render.tess.uniformLevel)
    throw InputError("--bench-scene measures the view's adaptive levels; drop --tess");
  SceneInputs in;
  in.reference = readReferenceLevels(options.reference);
  const ReferenceLevels& reference = in.reference;
  in.recorded = assetMeshHash(asset);
  if (in.recorded.empty())
    throw InputError(assetName + " records no input mesh hash (META inputs.mesh); --bench-scene needs an asset "
                                 "from cubist-bake to match it with " + reference.json.string());
  if (in.recorded != reference.meshContentHash)
    throw InputError(reference.json.string() + " was written from a mesh of content hash " +
                     reference.meshContentHash + ", but " + assetName + " was baked from " + in.recorded +
                     "; write the levels from the asset's own input mesh");
  in.input = readBinaryPly(reference.input);
  for (const ReferenceLevel& level : reference.levels) {
    in.levels.push_back(readBinaryPly(level.file));
    if (in.levels.back().indices.size() != 3 * level.triangles)
      throw InputError(level.file.string() + " has " + std::to_string(in.levels.back().indices.size() / 3) +
                       " triangles where " + reference.json.string() + " says " + std::to_string(level.triangles));
  }
  in.patches = buildPatchMesh(asset);
  in.mismatch = boxMismatch(asset, in.patches, in.input);
  if (in.mismatch > kBoxTolerance)
    throw InputError(assetName + "'s displaced surface and " + reference.input.string() +
                     " are not in the same coordinates: their bounding boxes differ by " +
                     fixed(100.0 * in.mismatch, 1) + "% of the diagonal");
  glm::vec3 lo(INFINITY), hi(-INFINITY);
  for (const glm::vec3& p : in.input.positions) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
  in.framing.center = 0.5f * (lo + hi);
  for (const glm::vec3& p : in.input.positions)
    in.framing.radius = std::max(in.framing.radius, glm::length(p - in.framing.center));
  return in;
}

// The three variants on one device: the view's own renderer (culling, the uniform far field),
// framed as the meshes are (its DrawMesh's sphere sets the orbit target and the depth range), the
// input mesh drawn whole, and the meshoptimizer chain.
class SceneBench {
public:
  SceneBench(const Asset& asset, const SceneInputs& in, const RenderOptions& render, const SceneBenchOptions& options,
             const GpuOptions& gpu)
      : in_(in), render_(render), options_(options), headless_(vk::createHeadlessGpu(gpu)),
        device_(withTessellation(*headless_.device)), extent_{options.width, options.height}, target_(device_, extent_),
        cubist_(device_, asset, cubistFraming(asset, in.framing), &in.patches, target_.pass(), render.tess.spacing),
        meshLayout_(vk::createBaseLayout(device_.get())),
        meshPipeline_(vk::createGraphicsPipeline(device_.get(), meshDesc(), meshLayout_.get(), target_.pass())),
        instanceBuffer_(vk::createDeviceBuffer(device_, bytesOf(kInstance), VK_BUFFER_USAGE_VERTEX_BUFFER_BIT)),
        whole_(uploadMesh(device_, in.input)), statistics_(device_) {
    for (const IndexedMesh& level : in.levels) {
      chain_.push_back(uploadMesh(device_, level));
      chainBytes_ += chain_.back().bytes();
    }
    // The frame cleared and nothing drawn: the background as the target stores it.
    const RgbaImage empty = snapshot(device_, target_, nullptr, [](VkCommandBuffer) {}).image;
    background_ = {empty.pixels[0], empty.pixels[1], empty.pixels[2]};
  }

  void writeHeader(const std::string& assetName, std::ostream& out) const;
  void writeRow(double share, std::ostream& out);

private:
  static constexpr std::array<uint32_t, 2> kInstance = {0u, 0u};  // patch 0, no irregular corners: unused when shaded

  static const vk::Device& withTessellation(const vk::Device& device) {
    if (!device.features().tessellationShader)
      throw InputError("the Vulkan device has no tessellation shaders; --bench-scene draws the ACC surface with them");
    return device;
  }

  static DrawMesh cubistFraming(const Asset& asset, const DrawMesh& framing) {
    DrawMesh out = buildDrawMesh(asset);
    out.center = framing.center;
    out.radius = framing.radius;
    return out;
  }

  DrawFn drawMesh(const MeshDraw& mesh, const gpu::DrawConstants& constants) const {
    return [this, mesh = &mesh, constants](VkCommandBuffer cmd) {
      setViewport(cmd, extent_);
      vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, meshPipeline_.get());
      vkCmdPushConstants(cmd, meshLayout_.get(), VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0,
                         sizeof(constants), &constants);
      const VkBuffer buffers[] = {mesh->vertices.buffer.get(), instanceBuffer_.buffer.get()};
      const VkDeviceSize offsets[] = {0, 0};
      vkCmdBindVertexBuffers(cmd, 0, 2, buffers, offsets);
      vkCmdBindIndexBuffer(cmd, mesh->indices.buffer.get(), 0, mesh->indexType);
      vkCmdDrawIndexed(cmd, mesh->indexCount, 1, 0, 0, 0);
    };
  }

  void writeImages(double share, const std::vector<Snapshot>& shots) const {
    if (!options_.imagesDir) return;
    std::filesystem::create_directories(*options_.imagesDir);
    const std::string names[] = {"cubist", "mesh", "lod"};
    for (std::size_t v = 0; v < shots.size(); ++v)
      writePng(*options_.imagesDir / (names[v] + "-" + fixed(100.0 * share, 0) + ".png"), shots[v].image);
  }

  const SceneInputs& in_;
  const RenderOptions& render_;
  const SceneBenchOptions& options_;
  vk::HeadlessGpu headless_;
  const vk::Device& device_;
  VkExtent2D extent_;
  vk::OffscreenTarget target_;
  vk::SceneRenderer cubist_;
  vk::UniquePipelineLayout meshLayout_;
  vk::UniquePipeline meshPipeline_;
  vk::Buffer instanceBuffer_;
  MeshDraw whole_;
  std::vector<MeshDraw> chain_;
  VkDeviceSize chainBytes_ = 0;
  const vk::PipelineStatistics statistics_;
  std::array<uint8_t, 3> background_{};
};

void SceneBench::writeHeader(const std::string& assetName, std::ostream& out) const {
  VkPhysicalDeviceProperties props;
  vkGetPhysicalDeviceProperties(device_.physical(), &props);
  const ReferenceLevels& reference = in_.reference;
  const uint32_t faces = static_cast<uint32_t>(in_.patches.acc.patches.size());
  out << "cubist-view --bench-scene: " << assetName << " (" << faces << " faces: " << in_.patches.regular.count
      << " Regular, " << in_.patches.gregory.count << " Gregory) against " << reference.input.string() << " ("
      << reference.inputTriangles << " triangles) and its " << reference.levels.size() << " meshoptimizer levels; "
      << extent_.width << "x" << extent_.height << ", " << props.deviceName << ".\n\n"
      << "Cubist: the view's draw, adaptive levels at " << render_.tess.pixelsPerSegment << " pixels per segment, "
      << (render_.tess.spacing == TessSpacing::FractionalOdd ? "fractional-odd" : "equal") << " spacing, displacement "
      << (render_.displacement && cubist_.hasDisplacement() ? "on" : "off") << ". Mesh: the input drawn whole "
      << "(indexed, area-weighted vertex normals, the base pass's shading). LOD: the level with the fewest triangles "
      << "whose Hausdorff distance to the input, times the pixels per unit at the model's centre, is at most "
      << options_.lodTauPixels << " px. Camera: azimuth " << render_.azimuthDegrees << ", elevation "
      << render_.elevationDegrees << ", around the input's bounding-box centre; its bounding sphere (radius "
      << in_.framing.radius << ") spans the frame height share. Coordinates: the displaced surface's bounding box "
      << "is within " << fixed(100.0 * in_.mismatch, 2) << "% of the diagonal of the input's (same input mesh hash "
      << in_.recorded << "). fps: median of " << options_.timedFrames << " interleaved rounds of one fence-timed frame "
      << "per variant after " << options_.warmupFrames << " warm-up rounds; ratios: median of per-round ratios. "
      << "Triangles: clipping invocations (pipeline statistics). Difference from the mesh's frame: mean absolute "
      << "RGB difference (1/255) / share of pixels with a channel off by more than 8/255, of the pixels covered in "
      << "either frame. Device memory: Cubist " << kib(cubist_.deviceBytes()) << " KiB, mesh " << kib(whole_.bytes())
      << " KiB, the whole LOD chain (" << chain_.size() << " levels, the finest the input itself) " << kib(chainBytes_)
      << " KiB.\n\n";
  out << "| frame height | px per unit | Cubist fps | mesh fps | LOD fps | Cubist / mesh | Cubist / LOD | "
         "Cubist triangles | mesh triangles | LOD triangles | LOD level: ratio, error px | "
      << kCubistDrawColumn
      << " | memory KiB: Cubist / mesh / LOD level | Cubist vs mesh | LOD vs mesh | within the LOD's difference | "
         "Cubist at level 32 vs mesh | mesh rows covered |\n";
  out << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n" << std::flush;
}

void SceneBench::writeRow(double share, std::ostream& out) {
  const vk::FrameView view{extent_,
                           render_.azimuthDegrees,
                           render_.elevationDegrees,
                           distanceForHeightShare(in_.framing.radius, share),
                           false,
                           ColorMode::Shaded,
                           false,
                           render_.tess,
                           render_.displacement,
                           render_.displacementScale,
                           glm::vec4(0.0f)};
  const gpu::PatchConstants patchConstants = vk::patchConstants(in_.framing, view);
  const gpu::DrawConstants meshConstants = vk::baseConstants(in_.framing, view);
  const double ppu = pixelsPerUnit(patchConstants.viewProjection, in_.framing.center, extent_.height);
  const std::size_t chosen = chooseLevel(in_.reference.levels, ppu, options_.lodTauPixels);

  vk::PatchDrawStats cubistStats;
  const std::vector<DrawFn> variants = {
      [&](VkCommandBuffer cmd) {
        setViewport(cmd, extent_);
        cubistStats = cubist_.record(cmd, view);
      },
      drawMesh(whole_, meshConstants), drawMesh(chain_[chosen], meshConstants)};
  std::vector<Snapshot> shots;
  for (const DrawFn& draw : variants) shots.push_back(snapshot(device_, target_, &statistics_, draw));
  writeImages(share, shots);
  const ImageDifference cubistDiff = compareFrames(shots[0].image, shots[1].image, background_);
  const ImageDifference lodDiff = compareFrames(shots[2].image, shots[1].image, background_);
  // The asset's own floor: its surface tessellated far finer than any screen needs (untimed).
  vk::FrameView finest = view;
  finest.tess.uniformLevel = 32.0f;
  finest.tess.uniformFarField = false;
  const ImageDifference finestDiff = compareFrames(
      snapshot(device_, target_, nullptr, [&](VkCommandBuffer cmd) { cubist_.record(cmd, finest); }).image,
      shots[1].image, background_);
  const bool withinBound =
      cubistDiff.meanAbsolute <= lodDiff.meanAbsolute && cubistDiff.overThresholdShare <= lodDiff.overThresholdShare;

  // Warm-up rounds, then rounds of one frame of each in turn, so that the variants share
  // whatever else the machine is doing (as --bench does).
  for (uint32_t frame = 0; frame < options_.warmupFrames; ++frame)
    for (const DrawFn& draw : variants) timeFrame(device_, target_, draw);
  std::vector<std::vector<double>> seconds(variants.size());
  std::vector<double> overMesh, overLod;
  for (uint32_t round = 0; round < options_.timedFrames; ++round) {
    for (std::size_t v = 0; v < variants.size(); ++v) seconds[v].push_back(timeFrame(device_, target_, variants[v]));
    overMesh.push_back(seconds[1].back() / seconds[0].back());
    overLod.push_back(seconds[2].back() / seconds[0].back());
  }

  const ReferenceLevel& level = in_.reference.levels[chosen];
  out << "| " << fixed(100.0 * share, 0) << "% | " << fixed(ppu, 1) << " | " << fixed(1.0 / median(seconds[0]), 1)
      << " | " << fixed(1.0 / median(seconds[1]), 1) << " | " << fixed(1.0 / median(seconds[2]), 1) << " | "
      << fixed(median(overMesh), 2) << " | " << fixed(median(overLod), 2) << " | " << count(shots[0].triangles)
      << " | " << count(shots[1].triangles) << " | " << count(shots[2].triangles) << " | " << ratioText(level.ratio)
      << ", " << fixed(level.hausdorff * ppu, 2) << " | " << cubistDrawCell(cubistStats) << " | "
      << kib(cubist_.deviceBytes()) << " / " << kib(whole_.bytes()) << " / " << kib(chain_[chosen].bytes()) << " | "
      << differenceCell(cubistDiff) << " | " << differenceCell(lodDiff) << " | " << (withinBound ? "yes" : "no")
      << " | " << differenceCell(finestDiff) << " | "
      << fixed(100.0 * coveredHeightShare(shots[1].image, background_), 0) << "% |\n"
      << std::flush;
}

}  // namespace

void runSceneBenchmark(const Asset& asset, const std::string& assetName, const RenderOptions& render,
                       const SceneBenchOptions& options, const GpuOptions& gpu, std::ostream& out) {
  const SceneInputs in = readSceneInputs(asset, assetName, render, options);
  SceneBench bench(asset, in, render, options, gpu);
  bench.writeHeader(assetName, out);
  for (const double share : options.heightShares) bench.writeRow(share, out);
}

RgbaImage renderMeshOffscreen(const IndexedMesh& mesh, const Asset& asset, const RenderOptions& options,
                              const GpuOptions& gpu) {
  const DrawMesh framing = buildDrawMesh(asset);  // the asset's sphere, as renderOffscreen frames it
  vk::HeadlessGpu headless = vk::createHeadlessGpu(gpu);
  const vk::Device& device = *headless.device;
  const VkExtent2D extent{options.width, options.height};
  vk::OffscreenTarget target(device, extent);
  vk::UniquePipelineLayout layout = vk::createBaseLayout(device.get());
  vk::UniquePipeline pipeline = vk::createGraphicsPipeline(device.get(), meshDesc(), layout.get(), target.pass());
  const std::vector<uint32_t> instance = {0u, 0u};
  vk::Buffer instanceBuffer = vk::createDeviceBuffer(device, bytesOf(instance), VK_BUFFER_USAGE_VERTEX_BUFFER_BIT);
  const MeshDraw draw = uploadMesh(device, mesh);
  const float aspect = float(options.width) / float(options.height);
  vk::FrameView view;
  view.extent = extent;
  view.azimuthDegrees = options.azimuthDegrees;
  view.elevationDegrees = options.elevationDegrees;
  view.distance = options.distance.value_or(framingDistance(framing.radius, aspect));
  const gpu::DrawConstants constants = vk::baseConstants(framing, view);
  vk::countedFrame(device, target, nullptr, [&](VkCommandBuffer cmd) {
    setViewport(cmd, extent);
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline.get());
    vkCmdPushConstants(cmd, layout.get(), VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0,
                       sizeof(constants), &constants);
    const VkBuffer buffers[] = {draw.vertices.buffer.get(), instanceBuffer.buffer.get()};
    const VkDeviceSize offsets[] = {0, 0};
    vkCmdBindVertexBuffers(cmd, 0, 2, buffers, offsets);
    vkCmdBindIndexBuffer(cmd, draw.indices.buffer.get(), 0, draw.indexType);
    vkCmdDrawIndexed(cmd, draw.indexCount, 1, 0, 0, 0);
  }, true);
  return target.pixels();
}

}  // namespace cubist::runtime
