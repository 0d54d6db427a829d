#pragma once
// A brush over the base mesh's paint texels (docs/design/painting.md): stamps and drags on a
// PaintSurface, cheap snapshots for undo, and the asset's paint chunk out.
#include <cstdint>
#include <memory>
#include <vector>

#include <glm/vec3.hpp>

#include "cubist/engine/asset.h"
#include "cubist/paint/paint_surface.h"

namespace cubist::paint {

// The paint resolution an asset gets when it has none yet: 32 x 32 texel cells a base face.
inline constexpr uint32_t kDefaultPaintResolution = 32;

struct BrushSettings {
  // Radius, as a share of the painted surface's bounding-box diagonal (PaintSurface::diagonal),
  // so one brush means the same on every model.
  float radius = 0.03f;
  glm::vec3 color{0.9f, 0.15f, 0.1f};  // sRGB, each in [0, 1]
  // The share of the radius painted at full strength; from there to the rim the strength falls
  // smoothly to 0 (1: a hard disc).
  float hardness = 0.5f;
  float opacity = 1.0f;  // the strength at the centre, in [0, 1]
  // A drag stamps every `spacing` radii along its path.
  float spacing = 0.25f;
};

// Throws InputError naming the setting and its range when a value is outside it.
void checkBrush(const BrushSettings& brush);

// The paint as the canvas holds it at one moment. Copying one costs a pointer a face: faces are
// shared until painted again (copy on write), so an editor can keep one per undo step.
struct PaintSnapshot {
  std::vector<std::shared_ptr<const std::vector<uint32_t>>> faces;  // null: unpainted
};

struct StampResult {
  uint32_t texels = 0;  // texels whose value changed (a shared texel counts once)
  uint32_t faces = 0;   // faces in whose pass a texel changed (each changed texel is counted in one face)
};

class PaintCanvas {
public:
  // The asset's paint, or none at kDefaultPaintResolution (or `resolution`, a power of two in
  // the chunk's range, where the asset has none; ignored where it has some).
  explicit PaintCanvas(const Asset& asset, uint32_t resolution = kDefaultPaintResolution);

  uint32_t resolution() const { return resolution_; }
  // Paints every texel, of a face that is not hidden, whose point on `surface` lies within the
  // brush's radius of `centre` (a point on that surface, e.g. a ray's hit). A texel on a base
  // face's edge or corner is one texel for all the faces that hold it: painted once, written
  // into each, and painted when one of them is not hidden.
  StampResult stamp(const PaintSurface& surface, const glm::vec3& centre, const BrushSettings& brush,
                    const std::vector<bool>& hidden = {});
  // Stamps from `from` to `to` every brush.spacing radii (`to` included, `from` not: a drag's
  // first stamp is a stamp()), each at the surface's texel point nearest the chord's, so a
  // drag between two distant hits follows the surface instead of cutting through it.
  StampResult drag(const PaintSurface& surface, const glm::vec3& from, const glm::vec3& to, const BrushSettings& brush,
                   const std::vector<bool>& hidden = {});

  PaintSnapshot snapshot() const { return {faces_}; }
  void restore(const PaintSnapshot& snapshot);

  uint32_t word(uint32_t face, uint32_t i, uint32_t j) const;
  // The chunk PANT's contents; faces nobody painted stay unstored.
  AssetPaint toAssetPaint() const;

private:
  uint32_t& writable(uint32_t face, uint32_t texel);
  uint32_t resolution_;
  std::vector<std::shared_ptr<const std::vector<uint32_t>>> faces_;
  std::vector<uint32_t> owners_;       // paintTexelOwners
  std::vector<uint32_t> aliasStart_;   // per owner texel: its other texels in aliases_
  std::vector<uint32_t> aliases_;
  // Per owner texel: the stamp that last weighed it, so a shared texel is weighed once a stamp.
  std::vector<uint32_t> weighedBy_;
  uint32_t stamps_ = 0;
};

}  // namespace cubist::paint
