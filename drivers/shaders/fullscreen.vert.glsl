// One triangle covering the viewport: (-1,-1), (3,-1), (-1,3). No vertex buffers.
#ifdef VULKAN
#define VERTEX_ID gl_VertexIndex
#else
#define VERTEX_ID gl_VertexID
#endif

void main() {
  vec2 p = vec2(float((VERTEX_ID & 1) * 4 - 1), float((VERTEX_ID & 2) * 2 - 1));
  gl_Position = vec4(p, 0.0, 1.0);
}
