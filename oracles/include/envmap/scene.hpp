// The seed's scene, exactly: a reflective or refractive object in front of the eye, its
// triangles, the camera, and per pixel what a conformant driver may draw there.
//
// Modelled no further than judging needs: one sample per pixel at its centre, no lighting,
// no depth (the object is convex and only the triangles facing the eye are drawn, so none
// overlap). The rules applied:
//  - Coverage: a pixel is drawn by the triangle that holds its centre (GL 4.6 §14.6.1, Vulkan
//    "Polygon Rasterization"), with vertex positions snapped to the sub-pixel grid (GL's
//    SUBPIXEL_BITS and Vulkan's subPixelPrecisionBits, at least 4 on both APIs). So within
//    RasterPrecision::margin() of an edge either triangle, or the background at the outline,
//    may draw it.
//  - Interpolation: perspective-correct barycentric interpolation of the vertex outputs (GL 4.6
//    §14.6.1 eq. 14.9, Vulkan "Barycentric Interpolation"): f = sum(a_i f_i / w_i) /
//    sum(a_i / w_i), a_i the screen-space barycentric coordinates of the pixel centre. Snapping
//    moves a_i, by at most what the snapped vertices' move gives; neither spec states the
//    arithmetic's error, so RasterPrecision names the float32 error the suite allows.
//  - The shaders' arithmetic: ball.hpp, vector_acceptance.hpp.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include "envmap/ball.hpp"
#include "envmap/lod.hpp"
#include "envmap/vector_acceptance.hpp"

namespace envmap {

enum class SceneObject : uint8_t { Cube, Sphere };
std::string_view objectName(SceneObject o);  // "cube", "sphere"
std::optional<SceneObject> objectFromName(std::string_view name);

// Triangles, three vertices each, in object space as the vertex shader receives them.
struct Mesh {
  std::vector<glm::vec3> positions, normals;
  size_t triangles() const { return positions.size() / 3; }
};
// The seed's cube: corners at +-0.5, six quads as quad(a, b, c, d) builds them (triangles a b c
// and a c d), each with the flat normal normalize(cross(b - a, c - b)).
Mesh seedCube();
// The unit sphere tessellated from an octahedron: each of its 8 faces cut into 4^level
// triangles, vertices pushed out to the sphere; the normal is the vertex's direction.
Mesh octasphere(int level);
constexpr int kMaxSphereLevel = 6;  // 32768 triangles

// Where the eye looks from: at the origin, down -Z; the object at `distance`, turned by yaw
// about Y, then pitch about X.
struct SceneView {
  int width = 128, height = 128;
  double fovYDegrees = 45.0;
  double distance = 3.2;
  double yawDegrees = 30.0, pitchDegrees = 25.0;
  bool operator==(const SceneView&) const = default;
};
// ModelView and Projection in float32, as the shader receives them. Projection maps depth to
// [0, 1] (inside both APIs' clip volumes).
struct SceneCamera {
  glm::mat4 modelView, projection;
};
SceneCamera sceneCamera(const SceneView& v);

struct RasterPrecision {
  int subPixelBits = 4;        // the least both APIs allow
  double positionUlps = 16.0;  // float32 error of the vertex transform and viewport, in ULPs of
                               // the frame size
  double edgeUlps = 8.0;       // of the edge functions, as a move of the pixel centre in ULPs
                               // of the frame size
  double blendUlps = 8.0;      // of the interpolated sum, in ULPs of sum |a_i f_i|
  // How far a snapped vertex may be from the exact one, in pixels: half a sub-pixel step on
  // each axis, and the float error of the transform.
  double snap(int width, int height) const;
  // The same move along one axis (the square a snapped vertex lies in, half its side).
  double snapPerAxis(int width, int height) const;
  // How far an edge may move: a pixel centre nearer than this may go to either side.
  double margin(int width, int height) const { return snap(width, height); }
};

// The object as drawn: the triangles that face the eye and their eye-space and screen data.
struct SceneGeometry {
  SceneObject object = SceneObject::Sphere;
  SceneView view;
  SceneCamera camera;
  Mesh front;  // what is drawn, in object space
  // Per front triangle vertex: eye-space position (double, from the float32 matrices and
  // positions), clip w, and window position (pixels; y = 0 at NDC -1).
  std::vector<glm::dvec3> eye;
  std::vector<double> w;
  std::vector<glm::dvec2> window;
  // Edges of front triangles that no other front triangle shares: the outline.
  std::vector<std::array<bool, 3>> outline;  // per triangle, edge k from vertex k to k+1
};
SceneGeometry sceneGeometry(SceneObject object, const Mesh& mesh, const SceneView& view);

// What may draw one pixel.
struct PixelCover {
  std::array<uint32_t, 8> tris{};  // front triangles that may draw it
  int count = 0;
  bool crowded = false;            // more than tris holds: which one drew it is not judged
  bool backgroundAllowed = false;  // no fragment may be written here
  bool certain = false;            // tris[0] holds the centre beyond any snapping
};
// Every pixel, row after row from y = 0: by walking each triangle's screen bounds.
std::vector<PixelCover> coverFrame(const SceneGeometry& g, const RasterPrecision& p);

// The perspective-correct barycentric coordinates of pixel centre (x, y) in front triangle t
// (eq. 14.9's weights a_i / w_i / sum a_j / w_j), and by an independent route: the eye ray
// through the pixel centre meeting the triangle's plane (what the tests compare).
glm::dvec3 perspectiveBarycentrics(const SceneGeometry& g, uint32_t t, double x, double y);
// The same weights for a triangle at window positions v (its clip w's in w[0..2]): snapped.
glm::dvec3 perspectiveWeights(const std::array<glm::dvec2, 3>& v, const double* w, double x,
                              double y);
glm::dvec3 rayBarycentrics(const SceneGeometry& g, uint32_t t, double x, double y);
// The eye-space direction of the ray through window position (x, y).
glm::dvec3 eyeRay(const SceneGeometry& g, double x, double y);

// What the shading of triangle t may give at pixel centre (x, y): a vector in one of `balls`,
// or the zero vector (refract beyond the critical angle) where zeroAllowed.
struct SceneShading {
  bool perVertex = true;
  bool refract = false;
  float eta = 1.0f;
};
struct VectorSet {
  std::vector<BallVec> balls;
  bool zeroAllowed = false;
  glm::dvec3 centre{0.0};  // the exact value (the zero vector where it refracts nowhere)
  bool contains(const glm::vec3& v) const;
  // How far v is outside, in radii (<= 1 inside): the least over the balls.
  double boundUnits(const glm::vec3& v) const;
};
// The vertex stage of triangle t, the same at every pixel: each vertex's eye-space position
// and normal, and per vertex (SceneShading::perVertex) the R or T it may give (for T the
// refracted ball, the zero vector, or either where its k may fall either side).
struct VertexStage {
  std::array<BallVec, 3> eyePos, eyeNormal;
  std::array<std::array<BallVec, 2>, 3> options;  // per vertex, the first `count` of them
  std::array<int, 3> count{};
  std::array<BallVec, 3> exact{};  // the exact R or T (the zero vector past the critical angle)
  bool zeroAllowed = false;        // every vertex may refract nowhere
};
VertexStage vertexStage(const SceneGeometry& g, uint32_t t, const SceneShading& s,
                        const ArithmeticPrecision& a);
// Every front triangle's, in order (what judging a frame computes once per tier).
std::vector<VertexStage> vertexStages(const SceneGeometry& g, const SceneShading& s,
                                      const ArithmeticPrecision& a);
VectorSet acceptShading(const SceneGeometry& g, const VertexStage& v, uint32_t t, double x,
                        double y, const SceneShading& s, const ArithmeticPrecision& a,
                        const RasterPrecision& p);
// The same, computing triangle t's vertex stage first.
VectorSet acceptShading(const SceneGeometry& g, uint32_t t, double x, double y,
                        const SceneShading& s, const ArithmeticPrecision& a,
                        const RasterPrecision& p);

// A 2 x 2 quad of triangle t's fragments from pixel (x0, y0) (lod.hpp QuadShading): what
// triangle t's shading computes at each of the four pixel centres (extrapolated past the
// triangle for helper invocations) with its vertices snapped together, each vertex at each
// corner of its snapping square (64 configurations; the first unmoved), and each value's own
// arithmetic per tier (acceptShading without snapping; v and strict the tiers' vertex stages).
// Nothing where a value is no single ball (refraction that may meet the critical angle).
std::optional<QuadShading> quadShading(const SceneGeometry& g, const VertexStage& v,
                                       const VertexStage& strict, uint32_t t, int x0, int y0,
                                       const SceneShading& s, const Tiers<ArithmeticPrecision>& a,
                                       const RasterPrecision& p);

// The exact surface's answer at pixel centre (x, y), the reference the viewer's error is
// scored against: the true sphere (radius 1) or the cube's own faces, its exact normal, and
// reflect or refract in double. Nothing where the eye ray misses the surface.
struct SurfaceHit {
  glm::dvec3 direction;  // reflected or refracted; zero beyond the critical angle
  glm::dvec3 normal;     // eye space, unit
};
std::optional<SurfaceHit> exactSurface(const SceneGeometry& g, double x, double y,
                                       const SceneShading& s);

}  // namespace envmap
