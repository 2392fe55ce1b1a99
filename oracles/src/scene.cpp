#include "envmap/scene.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

namespace envmap {
namespace {

constexpr double kEps = 0x1p-23;  // one float32 ULP, relative

double cross2(const glm::dvec2& a, const glm::dvec2& b) {
  return a.x * b.y - a.y * b.x;
}

// M * v for a float32 matrix and vector, as the shader's float32 arithmetic may give it: each
// component a sum of four products, in any order, fused or not, within 4 roundings of the
// largest partial sum (bounded by the sum of |terms|).
BallVec matVec(const ArithmeticPrecision& p, const glm::mat4& m, const glm::vec4& v) {
  BallVec out;
  for (int r = 0; r < 3; ++r) {
    double c = 0.0, mag = 0.0;
    for (int k = 0; k < 4; ++k) {
      const double t = double(m[k][r]) * double(v[k]);
      c += t;
      mag += std::fabs(t);
    }
    out[r] = {c, 4.0 * 2.0 * p.roundUlps * kEps * mag + 0x1p-52 * mag};
  }
  return out;
}

// The weights a driver may interpolate with at a pixel centre p: snapping moves each vertex by
// at most `snap`, so the point whose exact weights the driver uses is within snap * sum |a_k|
// of p (a convex combination of the vertices' moves), and the float32 edge functions move it
// by their own error. Sampled on the circle of that radius; kCurvature covers the weights'
// curvature between the samples (they are nearly affine over a fraction of a pixel).
constexpr int kWeightSamples = 8;
constexpr double kCurvature = 1.25;
struct Weights {
  glm::dvec3 b;
  std::array<glm::dvec3, kWeightSamples> moved;
};

// Interpolation of per-vertex balls with the weights: the exact centre, the spread the moved
// weights give, the vertices' own radii, and the sum's rounding.
BallVec blend(const std::array<BallVec, 3>& v, const Weights& w, const RasterPrecision& p) {
  BallVec out;
  for (int c = 0; c < 3; ++c) {
    double centre = 0.0, r = 0.0, mag = 0.0, spread = 0.0, reach = 0.0;
    for (int k = 0; k < 3; ++k) {
      centre += w.b[k] * v[k][c].c;
      mag += std::fabs(w.b[k] * v[k][c].c);
    }
    for (const glm::dvec3& m : w.moved) {
      double moved = 0.0;
      for (int k = 0; k < 3; ++k) moved += m[k] * v[k][c].c;
      spread = std::max(spread, std::fabs(moved - centre));
      for (int k = 0; k < 3; ++k) reach = std::max(reach, std::fabs(m[k] - w.b[k]));
    }
    for (int k = 0; k < 3; ++k) r += (std::fabs(w.b[k]) + kCurvature * reach) * v[k][c].r;
    const double total = r + kCurvature * spread + p.blendUlps * kEps * mag + 0x1p-52 * mag;
    out[c] = {centre, std::isfinite(total) ? total : INFINITY};
  }
  return out;
}

bool inside(const BallVec& b, const glm::vec3& v) {
  return b[0].contains(v.x) && b[1].contains(v.y) && b[2].contains(v.z);
}

using PositionKey = std::array<uint32_t, 3>;
PositionKey keyOf(const glm::vec3& p) {
  PositionKey k;
  std::memcpy(k.data(), &p, sizeof k);
  return k;
}

}  // namespace

std::string_view objectName(SceneObject o) {
  return o == SceneObject::Cube ? "cube" : "sphere";
}

std::optional<SceneObject> objectFromName(std::string_view name) {
  if (name == "cube") return SceneObject::Cube;
  if (name == "sphere") return SceneObject::Sphere;
  return std::nullopt;
}

Mesh seedCube() {
  const glm::vec3 v[8] = {{-0.5f, -0.5f, 0.5f}, {-0.5f, 0.5f, 0.5f},   {0.5f, 0.5f, 0.5f},
                          {0.5f, -0.5f, 0.5f},  {-0.5f, -0.5f, -0.5f}, {-0.5f, 0.5f, -0.5f},
                          {0.5f, 0.5f, -0.5f},  {0.5f, -0.5f, -0.5f}};
  const int quads[6][4] = {{1, 0, 3, 2}, {2, 3, 7, 6}, {3, 0, 4, 7},
                           {6, 5, 1, 2}, {4, 5, 6, 7}, {5, 4, 0, 1}};
  Mesh m;
  for (const auto& q : quads) {
    const glm::vec3 a = v[q[0]], b = v[q[1]], c = v[q[2]], d = v[q[3]];
    const glm::vec3 n = glm::normalize(glm::cross(b - a, c - b));  // the seed's quad()
    for (const glm::vec3& p : {a, b, c, a, c, d}) {
      m.positions.push_back(p);
      m.normals.push_back(n);
    }
  }
  return m;
}

Mesh octasphere(int level) {
  const int n = 1 << level;
  Mesh m;
  for (int face = 0; face < 8; ++face) {
    const double sx = face & 1 ? -1 : 1, sy = face & 2 ? -1 : 1, sz = face & 4 ? -1 : 1;
    glm::dvec3 a(sx, 0, 0), b(0, sy, 0), c(0, 0, sz);
    if (sx * sy * sz < 0) std::swap(b, c);  // counter-clockwise seen from outside
    // Grid point (i, j): the integer combination (n - i - j) a + i b + j c, exact in double,
    // so a point on an edge is the same on both faces that share it.
    auto point = [&](int i, int j) {
      const glm::dvec3 p = double(n - i - j) * a + double(i) * b + double(j) * c;
      return glm::vec3(p / glm::length(p));
    };
    auto add = [&](glm::vec3 p, glm::vec3 q, glm::vec3 r) {
      for (const glm::vec3& x : {p, q, r}) {
        m.positions.push_back(x);
        m.normals.push_back(x);
      }
    };
    for (int i = 0; i < n; ++i)
      for (int j = 0; i + j < n; ++j) {
        add(point(i, j), point(i + 1, j), point(i, j + 1));
        if (i + j < n - 1) add(point(i + 1, j), point(i + 1, j + 1), point(i, j + 1));
      }
  }
  return m;
}

SceneCamera sceneCamera(const SceneView& v) {
  glm::dmat4 mv = glm::translate(glm::dmat4(1.0), glm::dvec3(0.0, 0.0, -v.distance));
  mv = glm::rotate(mv, glm::radians(v.pitchDegrees), glm::dvec3(1.0, 0.0, 0.0));
  mv = glm::rotate(mv, glm::radians(v.yawDegrees), glm::dvec3(0.0, 1.0, 0.0));
  const glm::dmat4 proj =
      glm::perspectiveRH_ZO(glm::radians(v.fovYDegrees), double(v.width) / double(v.height),
                            v.distance - 2.0, v.distance + 2.0);
  return {glm::mat4(mv), glm::mat4(proj)};
}

double RasterPrecision::snap(int width, int height) const {
  const double grid = std::ldexp(1.0, -(subPixelBits + 1));  // half a step, per axis
  return std::sqrt(2.0) * grid + positionUlps * kEps * double(std::max(width, height));
}

double RasterPrecision::snapPerAxis(int width, int height) const {
  return std::ldexp(1.0, -(subPixelBits + 1)) +
         positionUlps * kEps * double(std::max(width, height));
}

SceneGeometry sceneGeometry(SceneObject object, const Mesh& mesh, const SceneView& view) {
  SceneGeometry g;
  g.object = object;
  g.view = view;
  g.camera = sceneCamera(view);
  const glm::dmat4 mv(g.camera.modelView), proj(g.camera.projection);
  for (size_t t = 0; t < mesh.triangles(); ++t) {
    glm::dvec3 e[3];
    for (int k = 0; k < 3; ++k) e[k] = glm::dvec3(mv * glm::dvec4(mesh.positions[3 * t + k], 1.0));
    const glm::dvec3 n = glm::cross(e[1] - e[0], e[2] - e[0]);  // outward: the meshes wind so
    if (!(glm::dot(n, e[0]) < 0.0)) continue;                   // faces the eye at the origin
    for (int k = 0; k < 3; ++k) {
      g.front.positions.push_back(mesh.positions[3 * t + k]);
      g.front.normals.push_back(mesh.normals[3 * t + k]);
      const glm::dvec4 c = proj * glm::dvec4(e[k], 1.0);
      g.eye.push_back(e[k]);
      g.w.push_back(c.w);
      g.window.push_back(
          {(c.x / c.w + 1.0) * 0.5 * view.width, (c.y / c.w + 1.0) * 0.5 * view.height});
    }
  }
  std::map<std::pair<PositionKey, PositionKey>, int> edges;
  auto edgeKey = [&](size_t t, int k) {
    PositionKey a = keyOf(g.front.positions[3 * t + k]),
                b = keyOf(g.front.positions[3 * t + (k + 1) % 3]);
    return a < b ? std::make_pair(a, b) : std::make_pair(b, a);
  };
  const size_t tris = g.front.triangles();
  for (size_t t = 0; t < tris; ++t)
    for (int k = 0; k < 3; ++k) ++edges[edgeKey(t, k)];
  g.outline.resize(tris);
  for (size_t t = 0; t < tris; ++t)
    for (int k = 0; k < 3; ++k) g.outline[t][k] = edges[edgeKey(t, k)] == 1;
  return g;
}

std::vector<PixelCover> coverFrame(const SceneGeometry& g, const RasterPrecision& p) {
  const int W = g.view.width, H = g.view.height;
  const double m = p.margin(W, H);
  std::vector<PixelCover> cover(size_t(W) * H);
  std::vector<uint8_t> nearOutline(cover.size(), 0);
  for (uint32_t t = 0; t < g.front.triangles(); ++t) {
    const glm::dvec2* v = &g.window[3 * t];
    const double area = cross2(v[1] - v[0], v[2] - v[0]);
    if (area == 0.0) continue;  // no pixel centre lies inside a line
    const double s = area > 0.0 ? 1.0 : -1.0;
    double len[3];
    for (int k = 0; k < 3; ++k) len[k] = glm::length(v[(k + 1) % 3] - v[k]);
    const double x0 = std::min({v[0].x, v[1].x, v[2].x}) - m,
                 x1 = std::max({v[0].x, v[1].x, v[2].x}) + m;
    const double y0 = std::min({v[0].y, v[1].y, v[2].y}) - m,
                 y1 = std::max({v[0].y, v[1].y, v[2].y}) + m;
    const int px0 = std::max(0, int(std::floor(x0 - 0.5))),
              px1 = std::min(W - 1, int(std::ceil(x1 - 0.5)));
    const int py0 = std::max(0, int(std::floor(y0 - 0.5))),
              py1 = std::min(H - 1, int(std::ceil(y1 - 0.5)));
    for (int y = py0; y <= py1; ++y)
      for (int x = px0; x <= px1; ++x) {
        const glm::dvec2 c(x + 0.5, y + 0.5);
        // Inside: the depth, the least distance to an edge's line. Outside: the distance to the
        // triangle, the least distance to an edge's segment (beyond a sharp vertex the lines
        // pass near points the triangle does not). Snapping moves the triangle by <= m.
        double depth = INFINITY, away = INFINITY;
        bool outlineNear = false;
        for (int k = 0; k < 3; ++k) {
          const glm::dvec2 a = v[k], e = v[(k + 1) % 3] - a;
          depth = std::min(depth, s * cross2(e, c - a) / len[k]);
          const double u = std::clamp(glm::dot(c - a, e) / glm::dot(e, e), 0.0, 1.0);
          const double seg = glm::length(c - (a + u * e));
          away = std::min(away, seg);
          outlineNear = outlineNear || (seg < m && g.outline[t][k]);
        }
        if (depth < 0.0 && away > m) continue;
        PixelCover& pc = cover[size_t(y) * W + x];
        if (pc.count < int(pc.tris.size()))
          pc.tris[size_t(pc.count++)] = t;
        else
          pc.crowded = true;
        const double dmin = depth >= 0.0 ? depth : -away;
        if (dmin >= m) {
          pc.certain = true;
          std::swap(pc.tris[0], pc.tris[size_t(pc.count - 1)]);
        }
        if (outlineNear && dmin < m) nearOutline[size_t(y) * W + x] = 1;
      }
  }
  for (size_t i = 0; i < cover.size(); ++i)
    cover[i].backgroundAllowed = cover[i].count == 0 || (!cover[i].certain && nearOutline[i]);
  return cover;
}

glm::dvec3 perspectiveWeights(const std::array<glm::dvec2, 3>& v, const double* w, double x,
                              double y) {
  const glm::dvec2 p(x, y);
  const double area = cross2(v[1] - v[0], v[2] - v[0]);
  glm::dvec3 q;
  for (int k = 0; k < 3; ++k)  // a_k: the sub-triangle opposite vertex k, over the whole
    q[k] = cross2(v[(k + 1) % 3] - p, v[(k + 2) % 3] - p) / area / w[k];
  return q / (q.x + q.y + q.z);
}

glm::dvec3 perspectiveBarycentrics(const SceneGeometry& g, uint32_t t, double x, double y) {
  const glm::dvec2* v = &g.window[3 * t];
  return perspectiveWeights({v[0], v[1], v[2]}, &g.w[3 * t], x, y);
}

glm::dvec3 eyeRay(const SceneGeometry& g, double x, double y) {
  const glm::mat4& P = g.camera.projection;  // symmetric frustum: P[2][0] = P[2][1] = 0
  return {(2.0 * x / g.view.width - 1.0) / double(P[0][0]),
          (2.0 * y / g.view.height - 1.0) / double(P[1][1]), -1.0};
}

glm::dvec3 rayBarycentrics(const SceneGeometry& g, uint32_t t, double x, double y) {
  const glm::dvec3* e = &g.eye[3 * t];
  const glm::dvec3 r = eyeRay(g, x, y);
  const glm::dvec3 e1 = e[1] - e[0], e2 = e[2] - e[0], o = -e[0];
  const glm::dvec3 pv = glm::cross(r, e2), qv = glm::cross(o, e1);
  const double det = glm::dot(e1, pv);
  const double u = glm::dot(o, pv) / det, w = glm::dot(r, qv) / det;
  return {1.0 - u - w, u, w};
}

bool VectorSet::contains(const glm::vec3& v) const {
  if (v.x == 0.0f && v.y == 0.0f && v.z == 0.0f && zeroAllowed) return true;
  return std::any_of(balls.begin(), balls.end(), [&](const BallVec& b) { return inside(b, v); });
}

double VectorSet::boundUnits(const glm::vec3& v) const {
  double best = INFINITY;
  for (const BallVec& b : balls) {
    double worst = 0.0;
    for (int c = 0; c < 3; ++c) {
      const double err = std::fabs(double(v[c]) - b[c].c);
      worst = std::max(worst, err == 0.0 ? 0.0 : err / b[c].r);
    }
    best = std::min(best, worst);
  }
  return best;
}

VertexStage vertexStage(const SceneGeometry& g, uint32_t t, const SceneShading& s,
                        const ArithmeticPrecision& ap) {
  const BallArithmetic a(ap);
  VertexStage v;
  for (int k = 0; k < 3; ++k) {
    v.eyePos[k] = matVec(ap, g.camera.modelView, glm::vec4(g.front.positions[3 * t + k], 1.0f));
    v.eyeNormal[k] = matVec(ap, g.camera.modelView, glm::vec4(g.front.normals[3 * t + k], 0.0f));
  }
  if (!s.perVertex) return v;
  v.zeroAllowed = s.refract;  // where every vertex may refract nowhere: zero interpolated
  for (int k = 0; k < 3; ++k) {
    const BallVec I = a.normalize(v.eyePos[k]), N = a.normalize(v.eyeNormal[k]);
    int& n = v.count[k];
    if (!s.refract) {
      v.options[k][n++] = v.exact[k] = reflectBall(a, I, N);
      continue;
    }
    const RefractBounds r = refractBall(a, I, N, a.in(s.eta));
    if (r.refractedAllowed) v.options[k][n++] = r.t;
    if (r.zeroAllowed) v.options[k][n++] = BallVec{};
    v.zeroAllowed = v.zeroAllowed && r.zeroAllowed;
    v.exact[k] = r.k.c < 0.0 ? BallVec{} : r.t;
  }
  return v;
}

std::vector<VertexStage> vertexStages(const SceneGeometry& g, const SceneShading& s,
                                      const ArithmeticPrecision& a) {
  std::vector<VertexStage> out;
  const uint32_t n = uint32_t(g.front.positions.size() / 3);
  out.reserve(n);
  for (uint32_t t = 0; t < n; ++t) out.push_back(vertexStage(g, t, s, a));
  return out;
}

VectorSet acceptShading(const SceneGeometry& g, uint32_t t, double x, double y,
                        const SceneShading& s, const ArithmeticPrecision& ap,
                        const RasterPrecision& p) {
  return acceptShading(g, vertexStage(g, t, s, ap), t, x, y, s, ap, p);
}

VectorSet acceptShading(const SceneGeometry& g, const VertexStage& vs, uint32_t t, double x,
                        double y, const SceneShading& s, const ArithmeticPrecision& ap,
                        const RasterPrecision& p) {
  const BallArithmetic a(ap);
  // The weights the driver may use (Weights).
  const int W = g.view.width, H = g.view.height;
  Weights wt;
  wt.b = perspectiveBarycentrics(g, t, x, y);
  const glm::dvec2* v = &g.window[3 * t];
  const glm::dvec2 c(x, y);
  const double area = cross2(v[1] - v[0], v[2] - v[0]);
  double sumLambda = 0.0;
  for (int k = 0; k < 3; ++k)
    sumLambda += std::fabs(cross2(v[(k + 1) % 3] - c, v[(k + 2) % 3] - c) / area);
  const double reach = p.snap(W, H) * sumLambda + p.edgeUlps * kEps * double(std::max(W, H));
  for (int k = 0; k < kWeightSamples; ++k) {
    const double a = 2.0 * M_PI * k / kWeightSamples;
    wt.moved[size_t(k)] =
        perspectiveBarycentrics(g, t, x + reach * std::cos(a), y + reach * std::sin(a));
  }
  VectorSet out;
  if (!s.perVertex) {  // interpolated position and normal, shaded per pixel
    const BallVec I = a.normalize(blend(vs.eyePos, wt, p));
    const BallVec N = a.normalize(blend(vs.eyeNormal, wt, p));
    if (!s.refract) {
      out.balls.push_back(reflectBall(a, I, N));
      out.centre = centreOf(out.balls[0]);
      return out;
    }
    const RefractBounds r = refractBall(a, I, N, a.in(s.eta));
    if (r.refractedAllowed) out.balls.push_back(r.t);
    out.zeroAllowed = r.zeroAllowed;
    out.centre = r.k.c < 0.0 ? glm::dvec3(0.0) : centreOf(r.t);
    return out;
  }
  // Per vertex: each vertex's options (vertexStage), interpolated.
  out.zeroAllowed = vs.zeroAllowed;
  for (int i = 0; i < vs.count[0]; ++i)
    for (int j = 0; j < vs.count[1]; ++j)
      for (int k = 0; k < vs.count[2]; ++k)
        out.balls.push_back(blend({vs.options[0][i], vs.options[1][j], vs.options[2][k]}, wt, p));
  out.centre = centreOf(blend(vs.exact, wt, p));
  return out;
}

std::optional<SurfaceHit> exactSurface(const SceneGeometry& g, double x, double y,
                                       const SceneShading& s) {
  const glm::dvec3 r = glm::normalize(eyeRay(g, x, y));
  glm::dvec3 n;
  if (g.object == SceneObject::Sphere) {
    const glm::dvec3 centre(glm::dmat4(g.camera.modelView) * glm::dvec4(0.0, 0.0, 0.0, 1.0));
    const double rc = glm::dot(r, centre);
    const double disc = rc * rc - glm::dot(centre, centre) + 1.0;
    if (disc < 0.0) return std::nullopt;
    n = glm::normalize((rc - std::sqrt(disc)) * r - centre);
  } else {
    bool hit = false;
    for (uint32_t t = 0; t < g.front.triangles() && !hit; ++t) {
      const glm::dvec3 b = rayBarycentrics(g, t, x, y);
      if (b.x < 0.0 || b.y < 0.0 || b.z < 0.0) continue;
      const glm::dvec3* e = &g.eye[3 * t];
      n = glm::normalize(glm::cross(e[1] - e[0], e[2] - e[0]));
      hit = true;
    }
    if (!hit) return std::nullopt;
  }
  const double d = glm::dot(n, r);
  if (!s.refract) return SurfaceHit{r - 2.0 * d * n, n};
  const double eta = s.eta, k = 1.0 - eta * eta * (1.0 - d * d);
  if (k < 0.0) return SurfaceHit{glm::dvec3(0.0), n};
  return SurfaceHit{eta * r - (eta * d + std::sqrt(k)) * n, n};
}

}  // namespace envmap
