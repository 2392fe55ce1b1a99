// The render probe's colour: the direction the pixel's centre sees, unnormalized, alpha 1.
layout(location = 0) in vec3 direction;
layout(location = 0) out vec4 colour;

void main() {
  colour = vec4(direction, 1.0);
}
