// The render probe's layered draw (GL): the face's triangle sent to each of the six layers of
// the attached cube (gl_Layer, GL 4.6 §9.8: layer-face f of a cube map is face f of Table 9.3),
// each vertex with the direction that layer's camera sees there.
layout(std140, binding = 0) uniform Cameras { mat4 camera[6]; };
layout(triangles) in;
layout(triangle_strip, max_vertices = 18) out;
layout(location = 0) out vec3 direction;

void main() {
  for (int f = 0; f < 6; ++f) {
    for (int v = 0; v < 3; ++v) {
      gl_Layer = f;
      gl_Position = gl_in[v].gl_Position;
      vec4 w = camera[f] * vec4(gl_in[v].gl_Position.xy, 1.0, 1.0);
      direction = w.xyz / w.w;
      EmitVertex();
    }
    EndPrimitive();
  }
}
