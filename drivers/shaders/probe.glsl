// The probe body, shared by GL and Vulkan and by both stages. Defines set by the driver:
// PROBE_<KIND>, STAGE_FRAGMENT or STAGE_COMPUTE, OUT_VEC4S. Layouts: drivers/include/envmap/probe.hpp.

layout(std430, binding = 0) readonly buffer Inputs { vec4 inputs[]; };
layout(std140, binding = 1) uniform Params {
  uint count;  // samples in this draw or dispatch
  uint width;  // fragment stage: render target width
} params;
layout(binding = 2) uniform samplerCube envmap;

#ifdef STAGE_FRAGMENT
#define SAMPLE_CUBE(dir) texture(envmap, dir)  // as the seed's fragment shader samples
#else
#define SAMPLE_CUBE(dir) textureLod(envmap, dir, 0.0)  // no derivatives outside fragments
#endif

void probe(uint s, out vec4 o0, out vec4 o1) {
  o1 = vec4(0.0);
#if defined(PROBE_LOOKUP) || defined(PROBE_FACES)
  o0 = SAMPLE_CUBE(inputs[s].xyz);
#else
  vec3 I = inputs[2u * s].xyz;
  vec3 N = inputs[2u * s + 1u].xyz;
  float eta = inputs[2u * s].w;
#if defined(PROBE_REFLECT)
  o0 = vec4(reflect(I, N), 0.0);
#elif defined(PROBE_REFRACT)
  o0 = vec4(refract(I, N, eta), 0.0);
#elif defined(PROBE_ENVMAP_REFLECT)
  vec3 R = reflect(I, N);  // the seed: R = reflect(eyePos.xyz, N), then texture(texMap, R)
  o0 = vec4(R, 0.0);
  o1 = SAMPLE_CUBE(R);
#elif defined(PROBE_ENVMAP_REFRACT)
  vec3 T = refract(I, N, eta);  // the seed: T = refract(eyePos.xyz, N, iorefr)
  o0 = vec4(T, 0.0);
  o1 = SAMPLE_CUBE(T);
#endif
#endif
}
