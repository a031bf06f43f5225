#include "render/shaders.h"

namespace pgt::render::shaders {
namespace {

// Shared noise code. The lattice hash mixes the cell with two odd multipliers and the seed,
// then applies the PCG output permutation (Jarzynski & Olano, "Hash functions for GPU
// rendering", JCGT 2020): integer-only, so every eye, run and machine gets the same values.
#define PGT_NOISE_GLSL                                                                        \
  "uint hash(ivec2 c, uint seed) {\n"                                                      \
  "  uint v = (uint(c.x) * 0x8da6b343u) ^ (uint(c.y) * 0xd8163841u) ^ seed;\n"            \
  "  uint state = v * 747796405u + 2891336453u;\n"                                         \
  "  uint word = ((state >> ((state >> 28u) + 4u)) ^ state) * 277803737u;\n"               \
  "  return (word >> 22u) ^ word;\n"                                                       \
  "}\n"                                                                                    \
  "// Gradient (Perlin) noise with lattice spacing 1: zero at lattice points, so no flat\n"  \
  "// plateaus (value noise has them), and most energy between half and the full lattice\n"  \
  "// frequency. Gradients are hashed vectors in [-1,1]^2; result roughly in [-0.7, 0.7].\n"  \
  "float corner(ivec2 c, vec2 f, uint seed) {\n"                                           \
  "  uint h = hash(c, seed);\n"                                                             \
  "  vec2 g = vec2(float(h & 0xffffu), float(h >> 16u)) * (2.0 / 65535.0) - 1.0;\n"        \
  "  return dot(g, f);\n"                                                                  \
  "}\n"                                                                                    \
  "float gradient_noise(vec2 p, uint seed) {\n"                                            \
  "  vec2 i = floor(p);\n"                                                                 \
  "  vec2 f = p - i;\n"                                                                    \
  "  ivec2 c = ivec2(i);\n"                                                                \
  "  vec2 s = f * f * f * (f * (f * 6.0 - 15.0) + 10.0);\n"                                \
  "  float a = corner(c, f, seed), b = corner(c + ivec2(1, 0), f - vec2(1, 0), seed);\n"   \
  "  float d = corner(c + ivec2(0, 1), f - vec2(0, 1), seed);\n"                           \
  "  float e = corner(c + ivec2(1, 1), f - vec2(1, 1), seed);\n"                           \
  "  return mix(mix(a, b, s.x), mix(d, e, s.x), s.y);\n"                                   \
  "}\n"

}  // namespace

const char* const kSceneVertex = R"(#version 450 core
layout(location = 0) in vec3 a_position;   // scene coordinates, metres
layout(location = 1) in vec2 a_texcoord;   // surface coordinates, metres
layout(location = 2) in float a_albedo;
layout(location = 3) in float a_contrast;
layout(location = 4) in uint a_seed;
layout(location = 5) in uint a_id;
uniform mat4 u_view_projection;            // scene -> clip (reversed [0,1] depth)
out vec2 v_texcoord;
out float v_albedo;
out float v_contrast;
flat out uint v_seed;
flat out uint v_id;
void main() {
  gl_Position = u_view_projection * vec4(a_position, 1.0);
  v_texcoord = a_texcoord;
  v_albedo = a_albedo;
  v_contrast = a_contrast;
  v_seed = a_seed;
  v_id = a_id;
}
)";

const char* const kSceneFragment = "#version 450 core\n" PGT_NOISE_GLSL R"(
in vec2 v_texcoord;
in float v_albedo;
in float v_contrast;
flat in uint v_seed;
flat in uint v_id;
layout(location = 0) out vec4 o_grey;
layout(location = 1) out uint o_id;

const float kNu0 = 0.125;  // lattice frequency of octave 0, cycles per metre (8 m blobs)
const int kOctaves = 12;   // octave k: kNu0 * 2^k, up to 256 cycles/m (4 mm lattice)
// Each octave is rotated by a multiple of the golden angle so lattice axes never line up.
const vec2 kRotation[12] = vec2[12](
    vec2(1.0000, 0.0000), vec2(-0.7374, 0.6755), vec2(0.0874, -0.9962), vec2(0.6084, 0.7936),
    vec2(-0.9847, -0.1742), vec2(0.8438, -0.5367), vec2(-0.2596, 0.9657), vec2(-0.4609, -0.8874),
    vec2(0.9393, 0.3430), vec2(-0.9243, 0.3816), vec2(0.4238, -0.9057), vec2(0.2993, 0.9542));

void main() {
  // Band limit: with f metres per pixel (the larger screen-axis footprint), octave k has
  // t = log2(nu_k f) cycles per pixel (log2). Octaves fade in over t in [-5,-4], stay over
  // [-4,-2] and fade out over [-2,-1], i.e. nothing above 0.5 cycles/pixel and full weight
  // only up to 0.25; the weights of the (at most four) live octaves always sum to 3.
  float footprint = max(length(dFdx(v_texcoord)), length(dFdy(v_texcoord)));
  float t0 = log2(kNu0 * max(footprint, 1e-7));
  int k_lo = max(0, int(ceil(-5.0 - t0)));
  int k_hi = min(kOctaves - 1, int(floor(-1.0 - t0)));
  float sum = 0.0;
  float norm = 0.0;
  for (int k = k_lo; k <= k_hi; ++k) {
    float t = t0 + float(k);
    float w = clamp(t + 5.0, 0.0, 1.0) * clamp(-1.0 - t, 0.0, 1.0);
    vec2 r = kRotation[k];
    vec2 p = (kNu0 * exp2(float(k))) *
             vec2(r.x * v_texcoord.x - r.y * v_texcoord.y, r.y * v_texcoord.x + r.x * v_texcoord.y);
    sum += w * gradient_noise(p, v_seed + uint(k) * 0x9E3779B9u);
    norm += w * w;
  }
  // Constant-variance mix (each octave has about 0.2 std), so contrast does not depend on
  // how many octaves are live at this distance.
  float n = norm > 0.0 ? sum * inversesqrt(norm) : 0.0;
  float grey = v_albedo * (1.0 + 2.5 * v_contrast * n);
  o_grey = vec4(clamp(grey, 0.0, 1.0), 0.0, 0.0, 1.0);
  o_id = v_id;
}
)";

const char* const kSkyVertex = R"(#version 450 core
void main() {
  // One triangle covering the viewport, at depth 0: the far end of the reversed range.
  vec2 p = vec2(gl_VertexID == 1 ? 3.0 : -1.0, gl_VertexID == 2 ? 3.0 : -1.0);
  gl_Position = vec4(p, 0.0, 1.0);
}
)";

const char* const kSkyFragment = "#version 450 core\n" PGT_NOISE_GLSL R"(
uniform mat3 u_camera_to_world;  // camera axes (x right, y down, z optical) in the world
uniform vec2 u_principal;        // pixel-centre coordinates
uniform float u_focal;           // pixels
layout(location = 0) out vec4 o_grey;
layout(location = 1) out uint o_id;
void main() {
  // Window rows are image rows (the projection is flipped), pixel centres at +0.5.
  vec2 pixel = gl_FragCoord.xy - 0.5;
  vec3 d = normalize(u_camera_to_world * vec3((pixel - u_principal) / u_focal, 1.0));
  float elevation = asin(clamp(d.z, -1.0, 1.0));
  float azimuth = atan(d.y, d.x);
  // Direction-only texture: both eyes see the same sky at the same pixel (disparity 0, as
  // for depth +inf). Coordinates about one unit per pixel; octaves at 1/64..1/16 cycles/pixel.
  vec2 q = vec2(azimuth, elevation) * u_focal;
  float sum = 0.0;
  for (int k = 0; k < 3; ++k) sum += gradient_noise(q * (exp2(float(k)) / 64.0), 0x5eedu + uint(k));
  float grey = 0.6 + 0.2 * clamp(3.0 * elevation, 0.0, 1.0) + 0.2 * sum;
  o_grey = vec4(clamp(grey, 0.0, 1.0), 0.0, 0.0, 1.0);
  o_id = 0u;
}
)";

}  // namespace pgt::render::shaders
