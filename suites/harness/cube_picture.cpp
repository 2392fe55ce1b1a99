#include "cube_picture.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <fmt/format.h>

namespace envmap {

CubePicture::CubePicture(int n) : size(n) {
  for (auto& f : faces) f.assign(size_t(n) * n, glm::vec4(0.0f));
}

void writeCubeStream(std::FILE* out, const CubePicture& cube, const std::string& format,
                     const std::string& layout) {
  fmt::print(out, "envmap-cube 1 {} {} {}\n", cube.size, format, layout);
  for (const auto& f : cube.faces) std::fwrite(f.data(), sizeof(glm::vec4), f.size(), out);
}

std::optional<StreamedCube> cubeStreamHeader(const std::string& line, std::string& why) {
  std::istringstream head(line);
  std::string magic;
  int version = 0, n = 0;
  StreamedCube s;
  head >> magic >> version >> n >> s.format >> s.layout;
  if (!head || magic != "envmap-cube" || version != 1 || n < 1 || n > 65536) {
    why = "a malformed envmap-cube header";
    return std::nullopt;
  }
  s.cube = std::make_shared<CubeImage>(CubeImage{CubeImage::Format::Rgba32f, n, {}, {}});
  s.cube->colours = true;
  s.cube->rgba32f.resize(size_t(kFaceCount) * n * n * 4);
  return s;
}

glm::vec4 sampleCube(const CubeImage& cube, const glm::dvec3& d) {
  const glm::vec3 r(d);
  const Face f = selectFace(r);
  const FaceCoord st = faceCoord(r, f);
  const int n = cube.size;
  const double u = std::clamp(st.s * n - 0.5, 0.0, n - 1.0),
               v = std::clamp(st.t * n - 0.5, 0.0, n - 1.0);
  const int i0 = std::min(int(u), n - 1), j0 = std::min(int(v), n - 1);
  const int i1 = std::min(i0 + 1, n - 1), j1 = std::min(j0 + 1, n - 1);
  const float a = float(u - i0), b = float(v - j0);
  auto at = [&](int i, int j) {
    const float* t = &cube.rgba32f[((size_t(f) * n + j) * n + i) * 4];
    return glm::vec4(t[0], t[1], t[2], t[3]);
  };
  return (1 - a) * (1 - b) * at(i0, j0) + a * (1 - b) * at(i1, j0) + (1 - a) * b * at(i0, j1) +
         a * b * at(i1, j1);
}

std::shared_ptr<const CubeImage> resampleCube(const std::shared_ptr<const CubeImage>& source,
                                              int n) {
  const int N = source->size;
  if (N == n) return source;
  auto img = std::make_shared<CubeImage>(CubeImage{CubeImage::Format::Rgba32f, n, {}, {}});
  img->colours = true;
  img->rgba32f.reserve(size_t(6) * n * n * 4);
  const int k = (N + n - 1) / n;
  auto texel = [&](int f, int x, int y) {
    const float* t = &source->rgba32f[((size_t(f) * N + y) * N + x) * 4];
    return glm::dvec4(t[0], t[1], t[2], t[3]);
  };
  for (int f = 0; f < kFaceCount; ++f)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        glm::dvec4 sum(0.0);
        if (N % n == 0) {  // the k x k source texels under this one
          for (int y = j * k; y < (j + 1) * k; ++y)
            for (int x = i * k; x < (i + 1) * k; ++x) sum += texel(f, x, y);
        } else {  // k x k samples spread over the texel, each at its own direction
          for (int y = 0; y < k; ++y)
            for (int x = 0; x < k; ++x) {
              const double sc = 2.0 * (i + (x + 0.5) / k) / n - 1.0,
                           tc = 2.0 * (j + (y + 0.5) / k) / n - 1.0;
              sum += glm::dvec4(sampleCube(*source, directionOnFace(Face(f), sc, tc)));
            }
        }
        const glm::dvec4 mean = sum / double(k * k);
        img->rgba32f.insert(img->rgba32f.end(),
                            {float(mean.r), float(mean.g), float(mean.b), float(mean.a)});
      }
  return img;
}

}  // namespace envmap
