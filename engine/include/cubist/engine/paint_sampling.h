#ifndef CUBIST_ENGINE_PAINT_SAMPLING_H
#define CUBIST_ENGINE_PAINT_SAMPLING_H
// Addressing and sampling of an asset's paint (chunk PANT, docs/asset-format.md), compiled as
// C++ (the painting library, the exporter, the tests) and as GLSL (the viewer's fragment stage),
// like displacement_sampling.h, so both sides blend the same texels with the same weights.
//
// Layout. Paint has one resolution R for the whole asset (a power of two, kCubistPaintMin..Max),
// independent of the displacement's tile sizes: colour detail does not follow geometric detail,
// and most faces carry 4 x 4 displacement tiles. Texel-CORNER sampling as the tiles: texel
// (i, j) of a face holds the colour at (u, v) = (i / R, j / R), i along u (corner 0 -> 1), j
// along v (corner 0 -> 3), with the face's (u, v) convention of patch_eval.h; a face has
// (R + 1)^2 texels, row j then texel i. A texel is one RGBA8 word: red in the low byte, straight
// (not premultiplied) alpha, colour in sRGB. A face nobody painted stores nothing and reads as 0.
//
// Shared texels. The border texels of a face lie on its edges and corners; every face that holds
// the same point (the same edge at the same canonical position, the same vertex) holds the same
// word, which the reader checks. So the bilinear colour along an edge is the same 1D blend of the
// same words from either face: no seam at base-face edges.

#ifdef CUBIST_GLSL
#define CUBIST_PS_FN
#define CUBIST_PS_IN(T) in T
#else
#include <cmath>
#include <cstdint>

#include <glm/vec4.hpp>

#define CUBIST_PS_FN inline
#define CUBIST_PS_IN(T) const T&

namespace cubist::paint_sampling {
using vec4 = glm::vec4;
using uint = std::uint32_t;
using std::floor;
#endif

const uint kCubistPaintMinResolution = 4u;
const uint kCubistPaintMaxResolution = 256u;
const uint kCubistNoPaint = 0xffffffffu;  // a face's offset when it holds no paint

// Where texel (i, j) of a face sits in its run of (R + 1)^2 words.
CUBIST_PS_FN uint cubistPaintTexelIndex(uint resolution, uint i, uint j) { return j * (resolution + 1u) + i; }

// An RGBA8 word as four values in [0, 1] (still sRGB-encoded colour, straight alpha).
CUBIST_PS_FN vec4 cubistUnpackPaint(uint word) {
  return vec4(float(word & 255u), float((word >> 8) & 255u), float((word >> 16) & 255u), float(word >> 24)) *
         (1.0f / 255.0f);
}

// One axis of the bilinear cell around parameter t at resolution r: texel k and the weight f
// of texel k + 1.
struct CubistPaintAxis {
  uint k;
  float f;
};
CUBIST_PS_FN CubistPaintAxis cubistPaintAxis(float t, uint r) {
  t = t < 0.0f ? 0.0f : (t > 1.0f ? 1.0f : t);
  float c = t * float(r);
  float k = floor(c);
  if (k > float(r) - 1.0f) k = float(r) - 1.0f;
  CubistPaintAxis a;
  a.k = uint(k);
  a.f = c - k;
  return a;
}

// A word premultiplied: (rgb * a, a). Blending premultiplied keeps an unpainted neighbour (0)
// from darkening a stroke's rim: the colour is (rgb / a) of the blend, the coverage its a.
CUBIST_PS_FN vec4 cubistPremultipliedPaint(uint word) {
  vec4 c = cubistUnpackPaint(word);
  return vec4(c.x * c.w, c.y * c.w, c.z * c.w, c.w);
}

// The bilinear blend of four texels t00 (i, j), t10 (i + 1, j), t01 (i, j + 1), t11 (i + 1,
// j + 1), premultiplied (cubistPremultipliedPaint).
CUBIST_PS_FN vec4 cubistBlendPaint(CUBIST_PS_IN(vec4) t00, CUBIST_PS_IN(vec4) t10, CUBIST_PS_IN(vec4) t01,
                                   CUBIST_PS_IN(vec4) t11, float fx, float fy) {
  vec4 row0 = (1.0f - fx) * t00 + fx * t10;
  vec4 row1 = (1.0f - fx) * t01 + fx * t11;
  return (1.0f - fy) * row0 + fy * row1;
}

#ifndef CUBIST_GLSL
}  // namespace cubist::paint_sampling
#undef CUBIST_PS_FN
#undef CUBIST_PS_IN

// ---- The CPU side (engine/src/paint_sampling.cpp), C++ only ----
#include <vector>

#include <glm/vec3.hpp>

namespace cubist {

struct AssetBaseMesh;
struct AssetPaint;

// Which texels are one point of the surface: for every texel of every face (face-major, each
// face's (R + 1)^2 texels as paint_sampling.h lays them out) the index of the first texel, in
// that order, that holds the same point (itself for interior texels). Built from the quads'
// vertex ids alone; asserts that the mesh's faces are quads over existing vertices.
std::vector<uint32_t> paintTexelOwners(const AssetBaseMesh& base, uint32_t resolution);

// The word of texel (i, j) of `face`; 0 where the face holds no paint.
uint32_t paintWord(const AssetPaint& paint, uint32_t face, uint32_t i, uint32_t j);

// The bilinear paint of `face` at (u, v), premultiplied as the viewer blends it: (rgb * a, a),
// sRGB colour.
glm::vec4 samplePaint(const AssetPaint& paint, uint32_t face, float u, float v);

}  // namespace cubist
#endif

#endif  // CUBIST_ENGINE_PAINT_SAMPLING_H
