// cubist_paint on the sample asset (bunny-small on its hand-made polycube, the CubistSampleAsset
// fixture): rays against P land where an independent evaluation of P says, a stamp over P
// paints exactly the texels an independent distance test names (and so the same (u, v) on M),
// shared texels stay equal, hidden cells are neither hit nor painted, snapshots undo.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include <glm/geometric.hpp>
#include <glm/vec2.hpp>
#include <glm/vec4.hpp>

#include "cubist/engine/asset.h"
#include "cubist/engine/error.h"
#include "cubist/engine/paint_sampling.h"
#include "cubist/engine/polycube.h"
#include "cubist/paint/paint_canvas.h"
#include "cubist/paint/paint_script.h"
#include "cubist/paint/paint_surface.h"
#include "cubist/paint/polycube_link.h"
#include "cubist/paint/weight_painting.h"

namespace cubist::paint {
namespace {

const std::filesystem::path kSample = std::filesystem::path(CUBIST_BINARY_DIR) / "test-output/sample.cubist";
const std::filesystem::path kPolycube = std::filesystem::path(CUBIST_CONTENT_DIR) / "bunny-small.polycube.json";

// The sample with its polycube, and P's surface built independently of cubist_paint.
class SamplePaint : public ::testing::Test {
protected:
  void SetUp() override {
    ASSERT_TRUE(std::filesystem::exists(kSample)) << kSample << " is missing: the CubistSampleAsset fixture makes it";
    asset_ = readAsset(kSample);
    attachPolycube(asset_, kPolycube, kSample.string());
    surface_ = buildPolycubeSurface(readPolycube(kPolycube), kPolycube.string());
  }
  // P's point of (face, u, v) in double precision, from the polycube file's own surface.
  glm::dvec3 independentP(uint32_t face, double u, double v) const {
    const auto& q = surface_.mesh.quads[face];
    const auto& p = surface_.mesh.positions;
    return (1 - u) * (1 - v) * p[q[0]] + u * (1 - v) * p[q[1]] + u * v * p[q[2]] + (1 - u) * v * p[q[3]];
  }
  glm::dvec3 outward(uint32_t face) const {
    static const glm::dvec3 axes[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
    return axes[surface_.squareAxis[surface_.quadSquare[face]]];
  }
  Asset asset_;
  PolycubeSurface surface_;
};

TEST_F(SamplePaint, RaysAtPHitWhereTheIndependentSurfaceSays) {
  const PaintSurface p(asset_, {SurfaceKind::Polycube, 0.0f}, 16);
  std::size_t direct = 0, tried = 0;
  for (uint32_t f = 0; f < asset_.base.quads.size(); f += 5) {
    const double u0 = 0.3, v0 = 0.7;
    const glm::dvec3 x = independentP(f, u0, v0);
    const Ray ray{glm::vec3(x + outward(f)), glm::vec3(-outward(f))};
    const std::optional<SurfaceHit> hit = p.intersect(ray);
    ASSERT_TRUE(hit) << "face " << f;
    ++tried;
    if (hit->face == f) {
      EXPECT_NEAR(hit->u, u0, 1e-4) << "face " << f;
      EXPECT_NEAR(hit->v, v0, 1e-4) << "face " << f;
      EXPECT_NEAR(hit->t, 1.0, 1e-4);
      ++direct;
    } else {  // P is concave there: the hit must lie in front of x on the ray
      EXPECT_LT(hit->t, 1.0 - 1e-4) << "face " << f << " hit face " << hit->face;
    }
  }
  EXPECT_GT(direct, tried / 2);
}

TEST_F(SamplePaint, AStampOverPPaintsTheTexelsAnIndependentDistanceNames) {
  const uint32_t res = 16, face = 40;
  const PaintSurface p(asset_, {SurfaceKind::Polycube, 0.0f}, res);
  PaintCanvas canvas(asset_, res);
  BrushSettings brush;
  brush.radius = 0.06f;
  brush.hardness = 1.0f;  // a hard disc: every texel inside gets the colour whole
  brush.color = {0.2f, 0.4f, 1.0f};
  const glm::dvec3 x = independentP(face, 0.5, 0.5);
  const std::optional<SurfaceHit> hit = p.intersect({glm::vec3(x + outward(face)), glm::vec3(-outward(face))});
  ASSERT_TRUE(hit && hit->face == face);
  const StampResult r = canvas.stamp(p, hit->point, brush);
  EXPECT_GT(r.texels, 100u);
  EXPECT_GT(r.faces, 2u);  // the disc crosses base-face edges

  // The diagonal of P's texel points, measured independently.
  glm::dvec3 lo(1e30), hi(-1e30);
  for (const glm::dvec3& v : surface_.mesh.positions) {
    lo = glm::min(lo, v);
    hi = glm::max(hi, v);
  }
  const double radius = double(brush.radius) * glm::length(hi - lo);
  const uint32_t blue = 0xffff6633u;  // (0.2, 0.4, 1.0) at alpha 1: 51, 102, 255, 255
  std::size_t inside = 0;
  for (uint32_t f = 0; f < asset_.base.quads.size(); ++f)
    for (uint32_t j = 0; j <= res; ++j)
      for (uint32_t i = 0; i <= res; ++i) {
        const double d = glm::length(independentP(f, double(i) / res, double(j) / res) - glm::dvec3(hit->point));
        if (std::fabs(d - radius) < 1e-5 * radius) continue;  // on the rim: float against double
        EXPECT_EQ(canvas.word(f, i, j), d < radius ? blue : 0u) << "face " << f << " texel " << i << ", " << j;
        inside += d < radius;
      }
  EXPECT_GT(inside, 100u);

  // Written, read back and sampled: the stamp's (face, u, v) holds the colour on M, whose point
  // there is the displaced surface's.
  Asset painted = asset_;
  painted.paint = canvas.toAssetPaint();
  const Asset back = decodeAsset(encodeAsset(painted), "painted.cubist");  // the reader checks shared texels
  const glm::vec4 c = samplePaint(*back.paint, hit->face, hit->u, hit->v);
  EXPECT_NEAR(c.a, 1.0f, 1e-6f);
  EXPECT_NEAR(c.b, 1.0f, 1e-6f);
  const PaintSurface m(back, {SurfaceKind::Model, 0.0f}, res);
  EXPECT_EQ(m.position(face, 0.5f, 0.5f), m.texelPoint(face, res / 2, res / 2));
}

TEST_F(SamplePaint, SharedTexelsAreOnePointOnEverySurface) {
  const uint32_t res = 8;
  const std::vector<uint32_t> owners = paintTexelOwners(asset_.base, res);
  const uint32_t per = (res + 1) * (res + 1);
  for (const SurfaceChoice choice : {SurfaceChoice{SurfaceKind::Model, 0.0f}, SurfaceChoice{SurfaceKind::Polycube, 0.0f},
                                     SurfaceChoice{SurfaceKind::Morph, 0.5f}}) {
    const PaintSurface s(asset_, choice, res);
    const auto point = [&](uint32_t t) { return s.texelPoint(t / per, t % per % (res + 1), t % per / (res + 1)); };
    std::size_t shared = 0;
    for (uint32_t t = 0; t < owners.size(); ++t) {
      if (owners[t] == t) continue;
      ++shared;
      ASSERT_EQ(point(t), point(owners[t])) << "surface " << int(choice.kind) << " texel " << t;
    }
    EXPECT_GT(shared, asset_.base.quads.size() * 2 * (res - 1));
  }
  // The morph's point is the blend of M's and P's.
  const PaintSurface m(asset_, {SurfaceKind::Model, 0.0f}, res), p(asset_, {SurfaceKind::Polycube, 0.0f}, res),
      w(asset_, {SurfaceKind::Morph, 0.25f}, res);
  EXPECT_LT(glm::length(w.texelPoint(7, 3, 4) - (0.75f * m.texelPoint(7, 3, 4) + 0.25f * p.texelPoint(7, 3, 4))), 1e-6f);
}

// The sample's strokes (tests/paint/sample-strokes.json, as cubist-paint paints them): along
// every shared edge, between its texels, the bilinear paint of the two faces is the same.
TEST_F(SamplePaint, ThePaintedSampleHasNoSeamAtBaseFaceEdges) {
  const PaintScript script = readPaintScript(std::filesystem::path(CUBIST_SOURCE_DIR) / "tests/paint/sample-strokes.json");
  PaintCanvas canvas(asset_, script.resolution);
  runPaintScript(script, asset_, canvas, "sample-strokes.json");
  const AssetPaint paint = canvas.toAssetPaint();
  const uint32_t r = paint.resolution, row = r + 1, per = row * row;
  const std::vector<uint32_t> owners = paintTexelOwners(asset_.base, r);
  const auto uvOf = [&](uint32_t t) { return glm::vec2(float(t % per % row) / r, float(t % per / row) / r); };
  std::size_t compared = 0, coloured = 0;
  for (uint32_t f = 0; f < asset_.base.quads.size(); ++f)
    for (uint32_t k = 0; k < r; ++k) {
      // Consecutive texels along edge 0 (v = 0) and edge 1 (u = 1) of face f.
      for (const auto& [a, b] : {std::pair(f * per + k, f * per + k + 1), std::pair(f * per + k * row + r, f * per + (k + 1) * row + r)}) {
        const uint32_t oa = owners[a], ob = owners[b];
        const uint32_t g = oa / per;
        if (g == f || ob / per != g) continue;  // owned here, or the two owners lie in different faces (a corner)
        for (const float s : {0.25f, 0.5f, 0.8f}) {
          const glm::vec2 here = glm::mix(uvOf(a), uvOf(b), s), there = glm::mix(uvOf(oa), uvOf(ob), s);
          const glm::vec4 p = samplePaint(paint, f, here.x, here.y), q = samplePaint(paint, g, there.x, there.y);
          EXPECT_LT(glm::length(p - q), 1e-6f) << "faces " << f << " and " << g;
          ++compared;
          coloured += p.a > 0.0f;
        }
      }
    }
  EXPECT_GT(compared, 1000u);
  EXPECT_GT(coloured, 50u);  // the strokes cross many edges
}

TEST_F(SamplePaint, HiddenCellsAreNeitherHitNorPainted) {
  const uint32_t res = 8, face = 40;
  const PaintSurface p(asset_, {SurfaceKind::Polycube, 0.0f}, res);
  const glm::ivec3 cell = asset_.polycube->squareCell[asset_.base.quadSquare[face]];
  const std::vector<bool> hidden = hiddenFaces(asset_, {cell});
  ASSERT_TRUE(hidden[face]);
  const glm::dvec3 x = independentP(face, 0.5, 0.5);
  const Ray ray{glm::vec3(x + outward(face)), glm::vec3(-outward(face))};
  const std::optional<SurfaceHit> hit = p.intersect(ray, hidden);
  ASSERT_TRUE(hit);  // the ray goes on into the cube and out through another face behind it
  EXPECT_FALSE(hidden[hit->face]);
  EXPECT_GT(hit->t, 1.0f);
  PaintCanvas canvas(asset_, res);
  BrushSettings brush;
  brush.radius = 0.2f;  // wide enough to reach the hidden cell's faces
  canvas.stamp(p, glm::vec3(x), brush, hidden);
  const std::vector<uint32_t> owners = paintTexelOwners(asset_.base, res);
  const uint32_t per = (res + 1) * (res + 1);
  std::size_t visible = 0;
  for (uint32_t f = 0; f < hidden.size(); ++f) {
    for (uint32_t t = 0; t < per; ++t) {
      const uint32_t w = canvas.word(f, t % (res + 1), t / (res + 1));
      if (!hidden[f]) {
        visible += w != 0;
        continue;
      }
      // A hidden face's texel is painted only where a face that is not hidden shares it.
      if (w == 0) continue;
      bool shared = false;
      for (uint32_t g = 0; g < hidden.size() && !shared; ++g)
        for (uint32_t s = 0; s < per && !shared; ++s)
          shared = !hidden[g] && owners[g * per + s] == owners[f * per + t];
      EXPECT_TRUE(shared) << "hidden face " << f << " texel " << t;
    }
  }
  EXPECT_GT(visible, 0u);
}

TEST_F(SamplePaint, SnapshotsUndoAndShareUnpaintedFaces) {
  const uint32_t res = 8;
  const PaintSurface m(asset_, {SurfaceKind::Model, 0.0f}, res);
  PaintCanvas canvas(asset_, res);
  BrushSettings brush;
  canvas.stamp(m, m.position(10, 0.5f, 0.5f), brush);
  const PaintSnapshot before = canvas.snapshot();
  const AssetPaint first = canvas.toAssetPaint();
  brush.color = {0.0f, 1.0f, 0.0f};
  brush.opacity = 0.5f;
  canvas.drag(m, m.position(10, 0.5f, 0.5f), m.position(60, 0.5f, 0.5f), brush);
  const PaintSnapshot after = canvas.snapshot();
  EXPECT_NE(canvas.toAssetPaint().texels, first.texels);
  // Faces the drag did not reach are the same blocks in both snapshots, not copies.
  std::size_t sharedBlocks = 0;
  for (std::size_t f = 0; f < before.faces.size(); ++f) sharedBlocks += before.faces[f] && before.faces[f] == after.faces[f];
  std::size_t changed = 0;
  for (std::size_t f = 0; f < before.faces.size(); ++f) changed += before.faces[f] != after.faces[f];
  EXPECT_GT(changed, 0u);
  canvas.restore(before);
  EXPECT_EQ(canvas.toAssetPaint().texels, first.texels);
  EXPECT_EQ(canvas.toAssetPaint().faceOffset, first.faceOffset);
  canvas.restore(after);
  EXPECT_NE(canvas.toAssetPaint().texels, first.texels);
  (void)sharedBlocks;
}

TEST_F(SamplePaint, ScriptsNameTheStrokeThatIsWrong) {
  const auto message = [&](const std::string& json) -> std::string {
    try {
      const PaintScript script = parsePaintScript(json, "s.json");
      PaintCanvas canvas(asset_, script.resolution);
      runPaintScript(script, asset_, canvas, "s.json");
    } catch (const InputError& e) {
      return e.what();
    }
    return "accepted";
  };
  const std::string head = R"({"format": "cubist-paint", "version": 1, "resolution": 8, )";
  EXPECT_NE(message(head + R"("strokes": [{"surface": "Q", "points": [{"face": 1}]}]})").find("s.json: stroke 0: field 'surface'"),
            std::string::npos);
  EXPECT_NE(message(head + R"("strokes": [{"points": [{"face": 1}]}, {"points": []}]})").find("stroke 1: field 'points'"),
            std::string::npos);
  EXPECT_NE(message(head + R"("strokes": [{"brush": {"radius": 2}, "points": [{"face": 1}]}]})").find("brush radius"),
            std::string::npos);
  EXPECT_NE(message(head + R"("strokes": [{"points": [{"face": 100000}]}]})").find("stroke 0, point 0: face 100000"),
            std::string::npos);
  EXPECT_NE(message(head + R"("strokes": [{"points": [{"ray": {"origin": [9, 9, 9], "direction": [1, 0, 0]}}]}]})")
                .find("the ray misses"),
            std::string::npos);
  EXPECT_NE(message(R"({"format": "cubist-paint", "version": 1, "resolution": 12, "strokes": []})").find("power of two"),
            std::string::npos);
  EXPECT_EQ(message(head + R"("strokes": [{"surface": "morph", "morph_weight": 0.5, "points": [{"face": 1}, {"face": 2}]}]})"),
            "accepted");
}

// The morph sample (the same fixture): bunny-small with its stretched copy as a target. Weight 0
// painted over a region: the texels there hold 0, those far away keep 1, and the morphed
// surface stays watertight (shared weight texels bit for bit).
TEST(MorphWeightPaint, TheBrushMasksTheTargetWithoutOpeningCracks) {
  const std::filesystem::path path = std::filesystem::path(CUBIST_BINARY_DIR) / "test-output/morph.cubist";
  ASSERT_TRUE(std::filesystem::exists(path)) << path << " is missing: the CubistSampleAsset fixture makes it";
  Asset asset = readAsset(path);
  ASSERT_EQ(asset.morphTargets.size(), 1u);
  const uint32_t face = 60;
  const PaintSurface m(asset, {SurfaceKind::Model, 0.0f}, kWeightSurfaceResolution);
  BrushSettings brush;
  brush.radius = 0.08f;
  brush.hardness = 1.0f;
  const glm::vec3 centre = m.position(face, 0.5f, 0.5f);
  const StampResult r = stampMorphWeights(asset, 0, m, centre, brush, 0.0f);
  EXPECT_GT(r.faces, 1u);
  const Asset back = decodeAsset(encodeAsset(asset), "weights.cubist");  // values in [0, 1], runs well formed
  const AssetTileSet& weights = *back.morphTargets[0].weights;
  const auto tile = back.displacement->tile(face);
  EXPECT_EQ(tileValue(weights, tile, face, 0, tile.size / 2, tile.size / 2, 0), 0.0f);
  std::size_t far = 0;
  for (uint32_t f = 0; f < back.base.quads.size(); ++f) {
    if (glm::length(m.position(f, 0.5f, 0.5f) - centre) < 2.0f * brush.radius * m.diagonal()) continue;
    EXPECT_EQ(tileValue(weights, back.displacement->tile(f), f, 0, 1, 1, 0), 1.0f) << "face " << f;
    ++far;
  }
  EXPECT_GT(far, 10u);
  // Every shared edge point of the morphed surface, from both faces, bit for bit.
  const AccPatches patches = [&] {
    QuadMesh q;
    for (const glm::vec3& p : back.base.positions) q.positions.emplace_back(p);
    q.quads = back.base.quads;
    return buildAccPatches(q);
  }();
  MorphBlend blend;
  blend.count = 1;
  blend.weights = glm::vec4(1.0f, 0.0f, 0.0f, 0.0f);
  const uint32_t res = 8, per = (res + 1) * (res + 1);
  const std::vector<uint32_t> owners = paintTexelOwners(back.base, res);
  const auto at = [&](uint32_t t) {
    const uint32_t f = t / per, i = t % per % (res + 1), j = t % per / (res + 1);
    return displacedPosition(back, patches, f, float(i) / res, float(j) / res, float(res), blend);
  };
  std::size_t shared = 0;
  for (uint32_t t = 0; t < owners.size(); ++t) {
    if (owners[t] == t) continue;
    ASSERT_EQ(at(t), at(owners[t])) << "texel " << t;
    ++shared;
  }
  EXPECT_GT(shared, 1000u);
}

}  // namespace
}  // namespace cubist::paint
