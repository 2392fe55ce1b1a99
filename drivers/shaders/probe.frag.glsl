// Fragment stage: the fragment at pixel (x, y) of the render target is sample y * width + x.
// Pixels past the last sample repeat it; their results are not read.
layout(location = 0) out vec4 out0;
#if OUT_VEC4S > 1
layout(location = 1) out vec4 out1;
#endif

void main() {
  uint s = uint(gl_FragCoord.y) * params.width + uint(gl_FragCoord.x);
  vec4 o0, o1;
  probe(min(s, params.count - 1u), o0, o1);
  out0 = o0;
#if OUT_VEC4S > 1
  out1 = o1;
#endif
}
