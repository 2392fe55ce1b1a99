// Compute stage: invocation s is sample s.
layout(local_size_x = 64) in;
layout(std430, binding = 3) writeonly buffer Outputs { vec4 outputs[]; };

void main() {
  uint s = gl_GlobalInvocationID.x;
  if (s >= params.count) return;
  vec4 o0, o1;
  probe(s, o0, o1);
  outputs[uint(OUT_VEC4S) * s] = o0;
#if OUT_VEC4S > 1
  outputs[uint(OUT_VEC4S) * s + 1u] = o1;
#endif
}
