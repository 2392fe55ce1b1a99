// The probe body, shared by GL and Vulkan and by both stages. Defines set by the driver:
// PROBE_<KIND>, METHOD_<METHOD>, STAGE_FRAGMENT or STAGE_COMPUTE, OUT_VEC4S; CUBE_ARRAY for a
// cube map array, its layer coordinate the input's w (the compare and mip probes': the case's,
// params.layer); SAMPLER_UINT or SAMPLER_INT for a cube of
// an integer format (its numbers returned as floats, exact below 2^24).
// Layouts and methods: drivers/probe/include/envmap/probe.hpp.

#ifdef METHOD_FLOAT16
#extension GL_EXT_shader_explicit_arithmetic_types_float16 : require
#endif

layout(std430, binding = 0) readonly buffer Inputs { vec4 inputs[]; };
layout(std140, binding = 1) uniform Params {
  uint count;  // samples in this draw or dispatch
  uint width;  // fragment stage: render target width
  uint layer;  // a shadow or mipmapped cube array's layer coordinate, as float bits (probe.hpp)
} params;
#if defined(PROBE_COMPARE) && defined(CUBE_ARRAY)
layout(binding = 2) uniform samplerCubeArrayShadow envmap;  // P = (direction, layer)
#elif defined(PROBE_COMPARE)
layout(binding = 2) uniform samplerCubeShadow envmap;  // the sampler compares (compare.hpp)
#elif defined(CUBE_ARRAY)
layout(binding = 2) uniform samplerCubeArray envmap;  // P = (direction, layer)
#elif defined(SAMPLER_UINT)
layout(binding = 2) uniform usamplerCube envmap;
#elif defined(SAMPLER_INT)
layout(binding = 2) uniform isamplerCube envmap;
#else
layout(binding = 2) uniform samplerCube envmap;
#endif
#if defined(METHOD_SPHERE_MAP) || defined(METHOD_EQUIRECT) || defined(METHOD_DUAL_PARABOLOID) || \
    defined(METHOD_OCTAHEDRAL)
#define MAP_METHOD
#endif
#if defined(METHOD_MANUAL_FACE) || defined(MAP_METHOD)
// manual-face: the cube's six layers; a parameterization: its own image (layers 0, 1)
layout(binding = 4) uniform sampler2DArray faces;
#endif

#if defined(STAGE_FRAGMENT) && !defined(METHOD_LOD)
#define SAMPLE_CUBE(dir) texture(envmap, dir)  // as the seed's fragment shader samples
#define SAMPLE_ARRAY(stl) texture(faces, stl)
#else
#define SAMPLE_CUBE(dir) textureLod(envmap, dir, 0.0)  // no derivatives outside fragments
#define SAMPLE_ARRAY(stl) textureLod(faces, stl, 0.0)
#endif

#ifdef METHOD_MANUAL_FACE
// Face selection in the shader (GL 4.6 Table 8.19; z over y over x at ties, the sign bit
// picking the face), then a 2D array sample at (s, t, layer).
vec4 lookup(vec3 r) {
  vec3 a = abs(r);
  bvec3 neg = bvec3(floatBitsToUint(r.x) >> 31u != 0u, floatBitsToUint(r.y) >> 31u != 0u,
                    floatBitsToUint(r.z) >> 31u != 0u);
  float ma, sc, tc, layer;
  if (a.z >= a.x && a.z >= a.y) {
    ma = a.z; layer = neg.z ? 5.0 : 4.0; sc = neg.z ? -r.x : r.x; tc = -r.y;
  } else if (a.y >= a.x) {
    ma = a.y; layer = neg.y ? 3.0 : 2.0; sc = r.x; tc = neg.y ? -r.z : r.z;
  } else {
    ma = a.x; layer = neg.x ? 1.0 : 0.0; sc = neg.x ? r.z : -r.z; tc = -r.y;
  }
  return SAMPLE_ARRAY(vec3(0.5 * (vec2(sc, tc) / ma + 1.0), layer));
}
#elif defined(MAP_METHOD)
// Other parameterizations at matched memory, each formula as oracles/include/envmap/
// parameterization.hpp cites it: (s, t, layer) of direction d, then NEAREST, clamp to edge.
vec3 mapCoord(vec3 d) {
#if defined(METHOD_SPHERE_MAP)
  vec3 r = normalize(d);  // GL SPHERE_MAP: m = 2 sqrt(rx^2 + ry^2 + (rz + 1)^2)
  float m = 2.0 * sqrt(r.x * r.x + r.y * r.y + (r.z + 1.0) * (r.z + 1.0));
  return vec3(r.x / m + 0.5, r.y / m + 0.5, 0.0);
#elif defined(METHOD_EQUIRECT)
  float s = atan(d.x, -d.z) * 0.15915494 + 0.5;  // 1 / 2pi
  float t = 0.5 - atan(d.y, length(d.xz)) * 0.31830989;  // 1 / pi
  return vec3(s, t, 0.0);
#elif defined(METHOD_DUAL_PARABOLOID)
  vec3 r = normalize(d);
  vec2 p = r.xy / (1.0 + abs(r.z));
  return vec3(p * 0.5 + 0.5, d.z >= 0.0 ? 0.0 : 1.0);
#else  // octahedral
  vec2 p = d.xy / (abs(d.x) + abs(d.y) + abs(d.z));
  if (d.z < 0.0)
    p = (1.0 - abs(p.yx)) * vec2(p.x >= 0.0 ? 1.0 : -1.0, p.y >= 0.0 ? 1.0 : -1.0);
  return vec3(p * 0.5 + 0.5, 0.0);
#endif
}
vec4 lookup(vec3 r) { return SAMPLE_ARRAY(mapCoord(r)); }
#elif defined(CUBE_ARRAY) && !defined(PROBE_COMPARE)
vec4 lookup(vec4 p) { return SAMPLE_CUBE(p); }
#elif !defined(PROBE_COMPARE)
vec4 lookup(vec3 r) { return vec4(SAMPLE_CUBE(r)); }
#endif
#ifdef CUBE_ARRAY
#define CUBE_P(s) inputs[s]  // (direction, layer coordinate)
#else
#define CUBE_P(s) inputs[s].xyz
#endif

vec3 reflectBy(vec3 I, vec3 N) {
#if defined(METHOD_EXPLICIT)
  return I - 2.0 * dot(N, I) * N;
#elif defined(METHOD_EXPLICIT_PRECISE)
  precise vec3 r = I - 2.0 * dot(N, I) * N;
  return r;
#elif defined(METHOD_SEED)
  vec3 V = -I;  // the lecture's R = 2(N.V)N - V, V pointing back at the eye
  return 2.0 * dot(N, V) * N - V;
#elif defined(METHOD_SEED_PRECISE)
  vec3 V = -I;
  precise vec3 r = 2.0 * dot(N, V) * N - V;
  return r;
#elif defined(METHOD_MEDIUMP)
  mediump vec3 i = I, n = N;
  mediump vec3 r = reflect(i, n);
  return r;
#elif defined(METHOD_FLOAT16)
  return vec3(reflect(f16vec3(I), f16vec3(N)));
#else
  return reflect(I, N);
#endif
}

vec3 refractBy(vec3 I, vec3 N, float eta) {
#if defined(METHOD_EXPLICIT)
  float d = dot(N, I);
  float k = 1.0 - eta * eta * (1.0 - d * d);
  return k < 0.0 ? vec3(0.0) : eta * I - (eta * d + sqrt(k)) * N;
#elif defined(METHOD_EXPLICIT_PRECISE)
  precise float d = dot(N, I);
  precise float k = 1.0 - eta * eta * (1.0 - d * d);
  precise vec3 t = k < 0.0 ? vec3(0.0) : eta * I - (eta * d + sqrt(max(k, 0.0))) * N;
  return t;
#elif defined(METHOD_HECKBERT)
  float c1 = -dot(N, I);
  float k = 1.0 - eta * eta * (1.0 - c1 * c1);
  return k < 0.0 ? vec3(0.0) : eta * I + (eta * c1 - sqrt(k)) * N;
#elif defined(METHOD_MEDIUMP)
  mediump vec3 i = I, n = N;
  mediump float e = eta;
  mediump vec3 t = refract(i, n, e);
  return t;
#elif defined(METHOD_FLOAT16)
  return vec3(refract(f16vec3(I), f16vec3(N), float16_t(eta)));
#else
  return refract(I, N, eta);
#endif
}

void probe(uint s, out vec4 o0, out vec4 o1) {
  o1 = vec4(0.0);
#if defined(PROBE_LOOKUP) || defined(PROBE_FACES)
  o0 = lookup(CUBE_P(s));
#elif defined(PROBE_COMPARE)
  // P = (direction, D_ref) (GLSL 4.60 §8.9.2). Compute shaders have no implicit derivatives:
  // zero gradients there (the cube has one level, its minification and magnification filters
  // the same, so the level of detail changes nothing).
#if defined(CUBE_ARRAY)
  // texture(samplerCubeArrayShadow, P, D_ref): no textureLod or textureGrad form (compute
  // runs gather alone).
  vec4 p = vec4(inputs[s].xyz, uintBitsToFloat(params.layer));
#if defined(METHOD_GATHER)
  o0 = textureGather(envmap, p, inputs[s].w);
#else
  o0 = vec4(texture(envmap, p, inputs[s].w), 0.0, 0.0, 0.0);
#endif
#elif defined(METHOD_GATHER)
  o0 = textureGather(envmap, inputs[s].xyz, inputs[s].w);  // the four taps compared
#elif defined(STAGE_FRAGMENT)
  o0 = vec4(texture(envmap, inputs[s]), 0.0, 0.0, 0.0);
#else
  o0 = vec4(textureGrad(envmap, inputs[s], vec3(0.0), vec3(0.0)), 0.0, 0.0, 0.0);
#endif
#elif defined(PROBE_GATHER)
#if defined(METHOD_BLUE_ALPHA)
  o0 = vec4(textureGather(envmap, CUBE_P(s), 2));
  o1 = vec4(textureGather(envmap, CUBE_P(s), 3));
#else
  o0 = vec4(textureGather(envmap, CUBE_P(s)));  // component 0
  o1 = vec4(textureGather(envmap, CUBE_P(s), 1));
#endif
#elif defined(PROBE_MIP)
  vec4 p = inputs[3u * s];
#if defined(CUBE_ARRAY)  // the case's layer coordinate (w is lambda or the bias)
#define MIP_P vec4(p.xyz, uintBitsToFloat(params.layer))
#else
#define MIP_P p.xyz
#endif
#if defined(METHOD_LOD)
  o0 = textureLod(envmap, MIP_P, p.w);
#elif defined(METHOD_GRAD)
  o0 = textureGrad(envmap, MIP_P, inputs[3u * s + 1u].xyz, inputs[3u * s + 2u].xyz);
#elif defined(METHOD_BIAS)
  o0 = texture(envmap, MIP_P, p.w);  // the quad's derivatives, lambda + bias
#elif defined(METHOD_QUERY_LOD)
  o0 = vec4(textureQueryLod(envmap, p.xyz), 0.0, 0.0);  // (level accessed, lambda')
#else
  o0 = texture(envmap, MIP_P);  // the derivatives of the 2 x 2 quad's directions
#endif
#else
  vec3 I = inputs[2u * s].xyz;
  vec3 N = inputs[2u * s + 1u].xyz;
  float eta = inputs[2u * s].w;
#if defined(PROBE_REFLECT)
  o0 = vec4(reflectBy(I, N), 0.0);
#elif defined(PROBE_REFRACT)
  o0 = vec4(refractBy(I, N, eta), 0.0);
#elif defined(PROBE_ENVMAP_REFLECT)
  vec3 R = reflect(I, N);  // the seed: R = reflect(eyePos.xyz, N), then texture(texMap, R)
  o0 = vec4(R, 0.0);
  o1 = lookup(R);
#elif defined(PROBE_ENVMAP_REFRACT)
  vec3 T = refract(I, N, eta);  // the seed: T = refract(eyePos.xyz, N, iorefr)
  o0 = vec4(T, 0.0);
  o1 = lookup(T);
#endif
#endif
}
