#include "envmap/colour.hpp"

#include <algorithm>
#include <cmath>

#include <glm/glm.hpp>

namespace envmap {
namespace {

constexpr double kPi = 3.14159265358979323846;
double radians(double deg) {
  return deg * kPi / 180.0;
}
double degrees(double rad) {
  return rad * 180.0 / kPi;
}

// IEC 61966-2-1 §5.2: linear sRGB to XYZ (D65).
constexpr double kToXyz[3][3] = {
    {0.4124, 0.3576, 0.1805}, {0.2126, 0.7152, 0.0722}, {0.0193, 0.1192, 0.9505}};

// CIE 15:2004 §8.2.1: f(t) = t^(1/3) above (6/29)^3, else t / (3 (6/29)^2) + 4/29.
double labF(double t) {
  constexpr double d = 6.0 / 29.0;
  return t > d * d * d ? std::cbrt(t) : t / (3.0 * d * d) + 4.0 / 29.0;
}

// A hue angle in degrees in [0, 360); 0 where a and b are both 0 (Sharma et al. eq. 4).
double hue(double b, double a) {
  if (a == 0.0 && b == 0.0) return 0.0;
  const double h = degrees(std::atan2(b, a));
  return h < 0.0 ? h + 360.0 : h;
}

}  // namespace

double srgbDecode(double c) {
  return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}

double srgbEncode(double x) {
  return x <= 0.0031308 ? 12.92 * x : 1.055 * std::pow(x, 1.0 / 2.4) - 0.055;
}

Lab labFromLinearSrgb(const glm::dvec3& rgb) {
  double xyz[3], white[3];
  for (int r = 0; r < 3; ++r) {
    xyz[r] = kToXyz[r][0] * rgb.r + kToXyz[r][1] * rgb.g + kToXyz[r][2] * rgb.b;
    white[r] = kToXyz[r][0] + kToXyz[r][1] + kToXyz[r][2];
  }
  const double fx = labF(xyz[0] / white[0]), fy = labF(xyz[1] / white[1]),
               fz = labF(xyz[2] / white[2]);
  return {116.0 * fy - 16.0, 500.0 * (fx - fy), 200.0 * (fy - fz)};
}

glm::dvec3 displayColour(const glm::dvec3& value, bool highDynamicRange) {
  // NaN shows as black, as a display shows it: max(0, NaN) is 0 in this order.
  const glm::dvec3 v(std::max(0.0, double(value.r)), std::max(0.0, double(value.g)),
                     std::max(0.0, double(value.b)));
  if (!highDynamicRange)
    return {srgbDecode(std::min(v.r, 1.0)), srgbDecode(std::min(v.g, 1.0)),
            srgbDecode(std::min(v.b, 1.0))};
  const double L = kToXyz[1][0] * v.r + kToXyz[1][1] * v.g + kToXyz[1][2] * v.b;
  if (!(L > 0.0) || !std::isfinite(L)) return std::isinf(L) ? glm::dvec3(1.0) : glm::dvec3(0.0);
  return glm::min(v * (1.0 / (1.0 + L)), glm::dvec3(1.0));  // v * L_d / L, L_d = L / (1 + L)
}

double ciede2000(const Lab& x, const Lab& y) {
  // Sharma, Wu and Dalal 2005, eqs. 2-17.
  const double c1 = std::hypot(x.a, x.b), c2 = std::hypot(y.a, y.b);
  const double cBar7 = std::pow((c1 + c2) / 2.0, 7.0), p25 = std::pow(25.0, 7.0);
  const double g = 0.5 * (1.0 - std::sqrt(cBar7 / (cBar7 + p25)));
  const double a1 = (1.0 + g) * x.a, a2 = (1.0 + g) * y.a;
  const double c1p = std::hypot(a1, x.b), c2p = std::hypot(a2, y.b);
  const double h1p = hue(x.b, a1), h2p = hue(y.b, a2);
  const double dL = y.L - x.L, dC = c2p - c1p;
  double dh = 0.0;
  if (c1p * c2p != 0.0) {
    dh = h2p - h1p;
    if (dh > 180.0) dh -= 360.0;
    if (dh < -180.0) dh += 360.0;
  }
  const double dH = 2.0 * std::sqrt(c1p * c2p) * std::sin(radians(dh / 2.0));
  const double lBar = (x.L + y.L) / 2.0, cBarP = (c1p + c2p) / 2.0;
  double hBar = h1p + h2p;
  if (c1p * c2p != 0.0) {
    if (std::fabs(h1p - h2p) <= 180.0)
      hBar /= 2.0;
    else
      hBar = hBar < 360.0 ? (hBar + 360.0) / 2.0 : (hBar - 360.0) / 2.0;
  }
  const double t =
      1.0 - 0.17 * std::cos(radians(hBar - 30.0)) + 0.24 * std::cos(radians(2.0 * hBar)) +
      0.32 * std::cos(radians(3.0 * hBar + 6.0)) - 0.20 * std::cos(radians(4.0 * hBar - 63.0));
  const double dTheta = 30.0 * std::exp(-std::pow((hBar - 275.0) / 25.0, 2.0));
  const double cBarP7 = std::pow(cBarP, 7.0);
  const double rC = 2.0 * std::sqrt(cBarP7 / (cBarP7 + p25));
  const double l50 = (lBar - 50.0) * (lBar - 50.0);
  const double sL = 1.0 + 0.015 * l50 / std::sqrt(20.0 + l50);
  const double sC = 1.0 + 0.045 * cBarP, sH = 1.0 + 0.015 * cBarP * t;
  const double rT = -std::sin(radians(2.0 * dTheta)) * rC;
  const double l = dL / sL, c = dC / sC, h = dH / sH;
  return std::sqrt(l * l + c * c + h * h + rT * c * h);
}

double viewerDeltaE(const glm::dvec3& a, const glm::dvec3& b, bool highDynamicRange) {
  return ciede2000(labFromLinearSrgb(displayColour(a, highDynamicRange)),
                   labFromLinearSrgb(displayColour(b, highDynamicRange)));
}

}  // namespace envmap
