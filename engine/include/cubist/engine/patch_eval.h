#ifndef CUBIST_ENGINE_PATCH_EVAL_H
#define CUBIST_ENGINE_PATCH_EVAL_H
// The one source of truth for evaluating ACC patches (like OpenSubdiv's patchBasis.h).
//
// This file compiles both as C++ (the engine's CPU evaluator, acc_patches.h) and as GLSL
// (a tessellation evaluation shader does `#define CUBIST_GLSL 1` and then includes it with
// GL_GOOGLE_include_directive). Everything is in float and written once, so the CPU and the
// GPU run the same formulas in the same operation order: they agree to ~1e-6 relative
// (the GPU may still fuse multiply-adds and use its own normalize outside `precise` code).
// Only the subset of syntax that both languages share is used: no references, no
// initialiser lists, no namespaces outside the C++ branch, parameters through the macros
// below, arrays by fixed size, float literals with the `f` suffix.
//
// Control-point layouts (xyz per point):
//  - Regular (kCubistPatchRegular, 16 points): bicubic Bezier, row-major b[4*j + i],
//    i along u, j along v; b[0] is corner 0 at (u,v) = (0,0), b[3] corner 1 (1,0),
//    b[15] corner 2 (1,1), b[12] corner 3 (0,1).
//  - Gregory (kCubistPatchGregory, 20 points): per corner k = 0..3, five points at 5k+0..4:
//    P (limit position), Ep (edge point towards corner k+1), Em (edge point towards corner
//    k-1), Fp (interior point that belongs to the edge k -> k+1), Fm (interior point of the
//    edge k -> k-1). Corners sit at (0,0), (1,0), (1,1), (0,1) as for Regular.
//
// Watertightness. Edge k of a face runs between its corners k and k+1: edge 0 is v = 0,
// edge 1 is u = 1, edge 2 is v = 1, edge 3 is u = 0. Its four control points (two limit
// corners, two edge points) are computed once per vertex / per edge by the builder and stored
// as the same floats in both faces. When u or v is exactly 0 or 1 the position is taken from
// cubistEvalEdge, which evaluates those four points in the canonical direction of the edge
// (from the lower global vertex id to the higher): bit k of edgeFlags says that the canonical
// direction runs against increasing u (edges 0, 2) or v (edges 1, 3), so that the canonical
// parameter is s = 1 - w instead of s = w. Two faces given complementary parameters along
// their shared edge (w and 1 - w, where 1 - (1 - w) == w in float: any k/2^m, any w in
// [0.5, 1]) therefore evaluate the identical float expression on identical inputs, and give
// bit-identical positions; corners come out exactly as the stored limit point. A caller whose two parameters are not exactly
// complementary (a tessellator's 1/3) should compute the canonical s itself and call
// cubistEvalEdge directly.

#ifdef CUBIST_GLSL
#define CUBIST_FN
#define CUBIST_IN(T) in T
#define CUBIST_OUT(T) out T
#define CUBIST_IN_ARRAY(T, name, n) in T name[n]
#define CUBIST_OUT_ARRAY(T, name, n) out T name[n]
#define CUBIST_PRECISE precise
#else
#include <cstdint>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#define CUBIST_FN inline
#define CUBIST_IN(T) const T&
#define CUBIST_OUT(T) T&
#define CUBIST_IN_ARRAY(T, name, n) const T (&name)[n]
#define CUBIST_OUT_ARRAY(T, name, n) T (&name)[n]
#define CUBIST_PRECISE

namespace cubist::patch_eval {
using vec3 = glm::vec3;
using uint = std::uint32_t;
using glm::cross;
using glm::dot;
using glm::normalize;
#endif

const uint kCubistPatchRegular = 0u;
const uint kCubistPatchGregory = 1u;

// Below this, u+v (or its mirror) counts as an exact Gregory corner: the blend weights are
// undefined there, and the interior point's basis weight is already below float resolution.
const float kCubistGregoryCornerEpsilon = 1e-12f;
// Partials whose cross product has sin^2(angle) below this are treated as degenerate
// (float rounding alone gives ~1e-14).
const float kCubistDegenerateSin2 = 1e-10f;
// How far a degenerate normal is re-evaluated towards the patch centre, in (u,v).
const float kCubistNormalNudge = 1e-3f;

// Cubic Bernstein polynomials at t, and their derivatives.
CUBIST_FN void cubistBernstein3(float t, CUBIST_OUT_ARRAY(float, b, 4),
                                CUBIST_OUT_ARRAY(float, d, 4)) {
  float s = 1.0f - t;
  b[0] = s * s * s;
  b[1] = 3.0f * t * s * s;
  b[2] = 3.0f * t * t * s;
  b[3] = t * t * t;
  d[0] = -3.0f * s * s;
  d[1] = 3.0f * s * s - 6.0f * t * s;
  d[2] = 6.0f * t * s - 3.0f * t * t;
  d[3] = 3.0f * t * t;
}

// A boundary curve from its four control points in canonical order, at canonical s.
// Everything is inline and `precise` so that the GPU cannot contract it differently in two
// invocations: at s = 0 it returns p0 and at s = 1 p3, bit for bit.
CUBIST_FN vec3 cubistEvalEdgeCurve(CUBIST_IN(vec3) p0, CUBIST_IN(vec3) p1, CUBIST_IN(vec3) p2,
                                   CUBIST_IN(vec3) p3, float s) {
  CUBIST_PRECISE float r = 1.0f - s;
  CUBIST_PRECISE float b0 = r * r * r;
  CUBIST_PRECISE float b1 = 3.0f * s * r * r;
  CUBIST_PRECISE float b2 = 3.0f * s * s * r;
  CUBIST_PRECISE float b3 = s * s * s;
  CUBIST_PRECISE vec3 point = b0 * p0 + b1 * p1 + b2 * p2 + b3 * p3;
  return point;
}

// Bicubic Bezier patch b (layout above) from the cubic Bernstein basis at u (bu, derivative
// bu1) and at v (bv, bv1): position and partial derivatives.
CUBIST_FN void cubistEvalBezierBasis(CUBIST_IN_ARRAY(vec3, b, 16), CUBIST_IN_ARRAY(float, bu, 4),
                                     CUBIST_IN_ARRAY(float, bu1, 4), CUBIST_IN_ARRAY(float, bv, 4),
                                     CUBIST_IN_ARRAY(float, bv1, 4), CUBIST_OUT(vec3) position,
                                     CUBIST_OUT(vec3) du, CUBIST_OUT(vec3) dv) {
  position = vec3(0.0f);
  du = vec3(0.0f);
  dv = vec3(0.0f);
  for (int j = 0; j < 4; ++j) {
    vec3 row = vec3(0.0f);
    vec3 rowDu = vec3(0.0f);
    for (int i = 0; i < 4; ++i) {
      row += bu[i] * b[4 * j + i];
      rowDu += bu1[i] * b[4 * j + i];
    }
    position += bv[j] * row;
    du += bv[j] * rowDu;
    dv += bv1[j] * row;
  }
}

// Bicubic Bezier patch b (layout above): position and partial derivatives.
CUBIST_FN void cubistEvalBezier(CUBIST_IN_ARRAY(vec3, b, 16), float u, float v,
                                CUBIST_OUT(vec3) position, CUBIST_OUT(vec3) du,
                                CUBIST_OUT(vec3) dv) {
  float bu[4];
  float bu1[4];
  float bv[4];
  float bv1[4];
  cubistBernstein3(u, bu, bu1);
  cubistBernstein3(v, bv, bv1);
  cubistEvalBezierBasis(b, bu, bu1, bv, bv1, position, du, dv);
}

// Gregory's rational blend of two interior points, (a fa + c fc) / (a + c), and its partial
// derivatives with respect to a and c. At the corner a = c = 0 it is undefined; the basis
// weight of the point is zero there, so any value does, and the derivative terms vanish.
CUBIST_FN void cubistGregoryBlend(float a, float c, CUBIST_IN(vec3) fa, CUBIST_IN(vec3) fc,
                                  CUBIST_OUT(vec3) point, CUBIST_OUT(vec3) dA,
                                  CUBIST_OUT(vec3) dC) {
  float sum = a + c;
  if (sum < kCubistGregoryCornerEpsilon) {
    point = 0.5f * (fa + fc);
    dA = vec3(0.0f);
    dC = vec3(0.0f);
    return;
  }
  float inv = 1.0f / sum;
  point = (a * inv) * fa + (c * inv) * fc;
  vec3 diff = (inv * inv) * (fa - fc);
  dA = c * diff;
  dC = -a * diff;
}

// Gregory patch g (layout above): the 16 Bezier points at (u,v) (interior ones blended),
// evaluated as a Bezier patch, plus the derivative terms of the blend weights.
CUBIST_FN void cubistEvalGregory(CUBIST_IN_ARRAY(vec3, g, 20), float u, float v,
                                 CUBIST_OUT(vec3) position, CUBIST_OUT(vec3) du,
                                 CUBIST_OUT(vec3) dv) {
  float U = 1.0f - u;
  float V = 1.0f - v;
  vec3 b[16];
  b[0] = g[0];
  b[1] = g[1];
  b[4] = g[2];
  b[3] = g[5];
  b[7] = g[6];
  b[2] = g[7];
  b[15] = g[10];
  b[14] = g[11];
  b[11] = g[12];
  b[12] = g[15];
  b[8] = g[16];
  b[13] = g[17];
  // Interior point of corner k blends Fp (weight: distance from the edge k-1 side) and Fm.
  vec3 dA0;
  vec3 dC0;
  vec3 dA1;
  vec3 dC1;
  vec3 dA2;
  vec3 dC2;
  vec3 dA3;
  vec3 dC3;
  cubistGregoryBlend(u, v, g[3], g[4], b[5], dA0, dC0);
  cubistGregoryBlend(v, U, g[8], g[9], b[6], dA1, dC1);
  cubistGregoryBlend(U, V, g[13], g[14], b[10], dA2, dC2);
  cubistGregoryBlend(V, u, g[18], g[19], b[9], dA3, dC3);
  float bu[4];
  float bu1[4];
  float bv[4];
  float bv1[4];
  cubistBernstein3(u, bu, bu1);
  cubistBernstein3(v, bv, bv1);
  cubistEvalBezierBasis(b, bu, bu1, bv, bv1, position, du, dv);
  // Chain rule: corner 0 blends with (a, c) = (u, v), corner 1 (v, 1-u), corner 2
  // (1-u, 1-v), corner 3 (1-v, u).
  du += (bu[1] * bv[1]) * dA0 - (bu[2] * bv[1]) * dC1 - (bu[2] * bv[2]) * dA2 +
        (bu[1] * bv[2]) * dC3;
  dv += (bu[1] * bv[1]) * dC0 + (bu[2] * bv[1]) * dA1 - (bu[2] * bv[2]) * dC2 -
        (bu[1] * bv[2]) * dA3;
}

// The four control points of edge `edge` in increasing u (edges 0, 2) or v (edges 1, 3).
CUBIST_FN void cubistEdgeControlPoints(uint kind, int edge, CUBIST_IN_ARRAY(vec3, cp, 20),
                                       CUBIST_OUT(vec3) p0, CUBIST_OUT(vec3) p1,
                                       CUBIST_OUT(vec3) p2, CUBIST_OUT(vec3) p3) {
  int i0;
  int i1;
  int i2;
  int i3;
  if (kind == kCubistPatchRegular) {
    // A row of b[4*j + i] (edge 0 is row 0, edge 2 row 3) or a column (edge 1 is column 3,
    // edge 3 column 0).
    int first = edge == 1 ? 3 : (edge == 2 ? 12 : 0);
    int stride = edge == 1 || edge == 3 ? 4 : 1;
    i0 = first;
    i1 = first + stride;
    i2 = first + 2 * stride;
    i3 = first + 3 * stride;
  } else {
    // Edge k runs from corner a = k to b = k+1 as P_a, Ep_a, Em_b, P_b (corner c's P, Ep, Em
    // at 5c, 5c+1, 5c+2); edges 2 and 3 run the other way in u / v.
    int a = 5 * edge;
    int b = 5 * ((edge + 1) & 3);
    if (edge < 2) {
      i0 = a;
      i1 = a + 1;
      i2 = b + 2;
      i3 = b;
    } else {
      i0 = b;
      i1 = b + 2;
      i2 = a + 1;
      i3 = a;
    }
  }
  p0 = cp[i0];
  p1 = cp[i1];
  p2 = cp[i2];
  p3 = cp[i3];
}

// Bit k of edgeFlags set: edge k's canonical direction runs against increasing u / v.
CUBIST_FN bool cubistEdgeReversed(uint edgeFlags, int edge) {
  return ((edgeFlags >> uint(edge)) & 1u) != 0u;
}

// Position on edge `edge` at canonical parameter s (0 at the lower vertex id).
CUBIST_FN vec3 cubistEvalEdge(uint kind, uint edgeFlags, CUBIST_IN_ARRAY(vec3, cp, 20),
                              int edge, float s) {
  vec3 p0;
  vec3 p1;
  vec3 p2;
  vec3 p3;
  cubistEdgeControlPoints(kind, edge, cp, p0, p1, p2, p3);
  if (cubistEdgeReversed(edgeFlags, edge)) return cubistEvalEdgeCurve(p3, p2, p1, p0, s);
  return cubistEvalEdgeCurve(p0, p1, p2, p3, s);
}

// The edge that (u,v) lies on exactly (v = 0 first, then v = 1, u = 0, u = 1), or -1.
CUBIST_FN int cubistBoundaryEdge(float u, float v) {
  if (v == 0.0f) return 0;
  if (v == 1.0f) return 2;
  if (u == 0.0f) return 3;
  if (u == 1.0f) return 1;
  return -1;
}

// Canonical parameter on that edge for the patch parameter w (u on edges 0, 2, v on 1, 3).
CUBIST_FN float cubistCanonicalEdgeParameter(uint edgeFlags, int edge, float w) {
  return cubistEdgeReversed(edgeFlags, edge) ? 1.0f - w : w;
}

// Position and partials of either kind of patch (no boundary special case).
CUBIST_FN void cubistEvalPatchPartials(uint kind, CUBIST_IN_ARRAY(vec3, cp, 20), float u,
                                       float v, CUBIST_OUT(vec3) position, CUBIST_OUT(vec3) du,
                                       CUBIST_OUT(vec3) dv) {
  if (kind == kCubistPatchRegular) {
    vec3 b[16];
    for (int i = 0; i < 16; ++i) b[i] = cp[i];
    cubistEvalBezier(b, u, v, position, du, dv);
  } else {
    cubistEvalGregory(cp, u, v, position, du, dv);
  }
}

// Unit normal du x dv; false when the partials are (nearly) parallel or zero.
CUBIST_FN bool cubistNormalFromPartials(CUBIST_IN(vec3) du, CUBIST_IN(vec3) dv,
                                        CUBIST_OUT(vec3) normal) {
  vec3 n = cross(du, dv);
  float len2 = dot(n, n);
  if (!(len2 > 0.0f) || len2 <= kCubistDegenerateSin2 * dot(du, du) * dot(dv, dv)) {
    return false;
  }
  normal = normalize(n);
  return true;
}

// The interior evaluation: position, unit normal and partials, without the boundary's edge
// curve (for a caller that evaluates the edge itself, as the evaluation stage does). Where the
// partials are degenerate (a collapsed corner tangent), the normal is taken a little towards
// the patch centre, and failing that from the corners' diagonals, which span the patch
// whenever it is not flat to a line.
CUBIST_FN void cubistEvalPatchInterior(uint kind, CUBIST_IN_ARRAY(vec3, cp, 20), float u, float v,
                                       CUBIST_OUT(vec3) position, CUBIST_OUT(vec3) normal,
                                       CUBIST_OUT(vec3) du, CUBIST_OUT(vec3) dv) {
  cubistEvalPatchPartials(kind, cp, u, v, position, du, dv);
  if (cubistNormalFromPartials(du, dv, normal)) return;
  vec3 nearPosition;
  vec3 nearDu;
  vec3 nearDv;
  float un = u + kCubistNormalNudge * (0.5f - u);
  float vn = v + kCubistNormalNudge * (0.5f - v);
  cubistEvalPatchPartials(kind, cp, un, vn, nearPosition, nearDu, nearDv);
  if (cubistNormalFromPartials(nearDu, nearDv, normal)) return;
  bool regular = kind == kCubistPatchRegular;
  vec3 c0 = cp[0];
  vec3 c1 = regular ? cp[3] : cp[5];
  vec3 c2 = regular ? cp[15] : cp[10];
  vec3 c3 = regular ? cp[12] : cp[15];
  vec3 n = cross(c2 - c0, c3 - c1);
  normal = dot(n, n) > 0.0f ? normalize(n) : vec3(0.0f, 0.0f, 1.0f);
}

// The full evaluation: cubistEvalPatchInterior, with the position from the canonical edge
// curve on the boundary.
CUBIST_FN void cubistEvalPatch(uint kind, uint edgeFlags, CUBIST_IN_ARRAY(vec3, cp, 20),
                               float u, float v, CUBIST_OUT(vec3) position,
                               CUBIST_OUT(vec3) normal, CUBIST_OUT(vec3) du,
                               CUBIST_OUT(vec3) dv) {
  cubistEvalPatchInterior(kind, cp, u, v, position, normal, du, dv);
  int edge = cubistBoundaryEdge(u, v);
  if (edge >= 0) {
    float w = (edge == 0 || edge == 2) ? u : v;
    position = cubistEvalEdge(kind, edgeFlags, cp, edge,
                              cubistCanonicalEdgeParameter(edgeFlags, edge, w));
  }
}

#ifndef CUBIST_GLSL
}  // namespace cubist::patch_eval
// The parameter macros are for this file only; C++ includers should not see them.
#undef CUBIST_FN
#undef CUBIST_IN
#undef CUBIST_OUT
#undef CUBIST_IN_ARRAY
#undef CUBIST_OUT_ARRAY
#undef CUBIST_PRECISE
#endif

#endif  // CUBIST_ENGINE_PATCH_EVAL_H
