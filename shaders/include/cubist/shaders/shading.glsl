// Lighting and patch colours for the base-mesh passes.
#ifndef CUBIST_SHADERS_SHADING_GLSL
#define CUBIST_SHADERS_SHADING_GLSL

// A 32-bit integer hash (Jarzynski & Olano, "Hash Functions for GPU Rendering", PCG):
// neighbouring patch ids get unrelated colours.
uint pcgHash(uint v) {
  uint state = v * 747796405u + 2891336453u;
  uint word = ((state >> ((state >> 28u) + 4u)) ^ state) * 277803737u;
  return (word >> 22u) ^ word;
}

// A saturated but not garish linear colour for an integer id.
vec3 patchColor(uint id) {
  // The editor's patches that the segmentation has not yet matched (paper Fig. 5): grey.
  if (id == 0xffffffffu) return vec3(0.42, 0.42, 0.42);
  uint h = pcgHash(id);
  float hue = float(h & 0xffffu) / 65536.0;
  float value = 0.55 + 0.45 * float((h >> 16u) & 0xffu) / 255.0;
  vec3 rgb = clamp(abs(mod(hue * 6.0 + vec3(0.0, 4.0, 2.0), 6.0) - 3.0) - 1.0, 0.0, 1.0);
  return value * mix(vec3(1.0), rgb, 0.7);
}

// Colour of a base face by its number of extraordinary corners (valence != 4), as the
// paper's Fig. 12a: 0 light grey, 1 yellow, 2 orange, 3 red, 4 purple.
vec3 irregularColor(uint corners) {
  const vec3 ramp[5] = vec3[5](vec3(0.78, 0.78, 0.76), vec3(0.95, 0.80, 0.15), vec3(0.95, 0.45, 0.08),
                               vec3(0.80, 0.08, 0.06), vec3(0.45, 0.10, 0.60));
  return ramp[min(corners, 4u)];
}

// A directional headlight (along the view direction) plus a sky/ground hemisphere ambient,
// so faces turned away from the light still read and up/down are told apart. Directional,
// not a point light: a flat face then has one colour, as a base mesh should look.
vec3 shade(vec3 albedo, vec3 normal, vec3 towardsLight) {
  vec3 n = normalize(normal);
  float diffuse = max(dot(n, towardsLight), 0.0);
  vec3 sky = vec3(0.36, 0.38, 0.42);
  vec3 ground = vec3(0.12, 0.10, 0.09);
  vec3 ambient = mix(ground, sky, 0.5 + 0.5 * n.y);
  return albedo * (ambient + 0.75 * vec3(diffuse));
}

#endif  // CUBIST_SHADERS_SHADING_GLSL
