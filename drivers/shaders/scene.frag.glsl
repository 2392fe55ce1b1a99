// The seed's fragment shader: texColor = texture(texMap, R). It writes the vector it looked up
// with too, so the judge can tell the interpolation's error from the lookup's. The seed's
// refraction mixes texColor with 0.3 white; that fixed blend is left out, so the texel ids
// read back whole. PER_FRAGMENT: R or T computed here from the interpolated eye position and
// normal.
layout(binding = 2) uniform samplerCube texMap;

#ifdef PER_VERTEX
layout(location = 0) in vec3 R;
#else
layout(location = 0) in vec3 eyePosition;
layout(location = 1) in vec3 eyeNormal;
layout(location = 2) flat in float eta;
#endif

layout(location = 0) out vec4 vector;
layout(location = 1) out vec4 texColor;

void main() {
#ifdef PER_VERTEX
  vec3 v = R;
#else
  vec3 N = normalize(eyeNormal);
  vec3 I = normalize(eyePosition);
#ifdef REFRACT
  vec3 v = refract(I, N, eta);
#else
  vec3 v = reflect(I, N);
#endif
#endif
  vector = vec4(v, 1.0);
  texColor = texture(texMap, v);
}
