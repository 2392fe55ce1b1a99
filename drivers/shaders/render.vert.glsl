// The render probe's draw (probe.hpp's RenderPath): one triangle covering a face, each vertex
// the world direction its face's camera sees there, camera * (x, y, 1, 1) over its w, which the
// rasterizer interpolates to each pixel's centre. LAYERED: the geometry shader picks the camera
// of each layer instead (GL); MULTIVIEW: gl_ViewIndex does (Vulkan).
#ifdef MULTIVIEW
#extension GL_EXT_multiview : require
#endif
#ifdef VULKAN
// The cameras in the probe's input buffer; the face is the draw's instance (firstInstance).
#define VERTEX_ID gl_VertexIndex
#define FACE gl_InstanceIndex
layout(std430, binding = 0) readonly buffer Cameras { mat4 camera[6]; };
#else
#define VERTEX_ID gl_VertexID
#define FACE face
layout(std140, binding = 0) uniform Cameras { mat4 camera[6]; };
layout(location = 0) uniform int face;
#endif
#ifndef LAYERED
layout(location = 0) out vec3 direction;
#endif

void main() {
  vec2 p = vec2(float((VERTEX_ID & 1) * 4 - 1), float((VERTEX_ID & 2) * 2 - 1));
  gl_Position = vec4(p, 0.0, 1.0);
#ifndef LAYERED
#ifdef MULTIVIEW
  vec4 w = camera[gl_ViewIndex] * vec4(p, 1.0, 1.0);
#else
  vec4 w = camera[FACE] * vec4(p, 1.0, 1.0);
#endif
  direction = w.xyz / w.w;
#endif
}
