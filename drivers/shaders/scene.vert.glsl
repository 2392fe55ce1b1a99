// The seed's vertex shaders, reflection and refraction, with their attributes and uniforms read
// from a storage buffer (drivers/include/envmap/driver.hpp, SceneDraw): ModelView, Projection,
// iorefr, then per vertex vPosition and Normal. Defines: PER_VERTEX (R or T computed here and
// interpolated, as the seed does) or PER_FRAGMENT (eye position and normal interpolated, R or T
// computed per pixel by scene.frag.glsl); REFLECT or REFRACT.
// Where this differs from the seed: the view vector is the eye-space position ModelView *
// vPosition (the seed's comment "calculate view vector V"; the seed's code reads vPosition, the
// same only when ModelView is the identity), normalized as GLSL 4.60 §8.5 asks of refract()'s I.
#ifdef VULKAN
#define VERTEX_ID gl_VertexIndex
#else
#define VERTEX_ID gl_VertexID
#endif

layout(std430, binding = 0) readonly buffer Inputs { vec4 inputs[]; };

#ifdef PER_VERTEX
layout(location = 0) out vec3 R;  // T for refraction
#else
layout(location = 0) out vec3 eyePosition;
layout(location = 1) out vec3 eyeNormal;
layout(location = 2) flat out float eta;
#endif

void main() {
  mat4 ModelView = mat4(inputs[0], inputs[1], inputs[2], inputs[3]);
  mat4 Projection = mat4(inputs[4], inputs[5], inputs[6], inputs[7]);
  float iorefr = inputs[8].x;
  vec4 vPosition = inputs[9 + 2 * VERTEX_ID];
  vec4 Normal = inputs[10 + 2 * VERTEX_ID];
  vec4 eyePos = ModelView * vPosition;
  gl_Position = Projection * eyePos;
  vec4 NN = ModelView * Normal;  // transform normal
#ifdef PER_VERTEX
  vec3 N = normalize(NN.xyz);
  vec3 I = normalize(eyePos.xyz);
#ifdef REFRACT
  R = refract(I, N, iorefr);
#else
  R = reflect(I, N);
#endif
#else
  eyePosition = eyePos.xyz;
  eyeNormal = NN.xyz;
  eta = iorefr;
#endif
}
