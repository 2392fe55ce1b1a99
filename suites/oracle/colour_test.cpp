// The viewer's colour error (colour.hpp): CIEDE2000 against the published test data, and the
// display colours it is taken between.
#include <cmath>

#include <gtest/gtest.h>

#include "envmap/colour.hpp"

namespace envmap {
namespace {

struct Pair {
  Lab x, y;
  double deltaE;
};

// Sharma, Wu and Dalal 2005, Table 1: all 34 pairs, including those across the hue angle's
// discontinuities (9-16) that a careless mean hue gets wrong, to its four decimals.
constexpr Pair kSharma[] = {
    {{50.0, 2.6772, -79.7751}, {50.0, 0.0, -82.7485}, 2.0425},
    {{50.0, 3.1571, -77.2803}, {50.0, 0.0, -82.7485}, 2.8615},
    {{50.0, 2.8361, -74.0200}, {50.0, 0.0, -82.7485}, 3.4412},
    {{50.0, -1.3802, -84.2814}, {50.0, 0.0, -82.7485}, 1.0000},
    {{50.0, -1.1848, -84.8006}, {50.0, 0.0, -82.7485}, 1.0000},
    {{50.0, -0.9009, -85.5211}, {50.0, 0.0, -82.7485}, 1.0000},
    {{50.0, 0.0, 0.0}, {50.0, -1.0, 2.0}, 2.3669},
    {{50.0, -1.0, 2.0}, {50.0, 0.0, 0.0}, 2.3669},
    {{50.0, 2.4900, -0.0010}, {50.0, -2.4900, 0.0009}, 7.1792},
    {{50.0, 2.4900, -0.0010}, {50.0, -2.4900, 0.0010}, 7.1792},
    {{50.0, 2.4900, -0.0010}, {50.0, -2.4900, 0.0011}, 7.2195},
    {{50.0, 2.4900, -0.0010}, {50.0, -2.4900, 0.0012}, 7.2195},
    {{50.0, -0.0010, 2.4900}, {50.0, 0.0009, -2.4900}, 4.8045},
    {{50.0, -0.0010, 2.4900}, {50.0, 0.0010, -2.4900}, 4.8045},
    {{50.0, -0.0010, 2.4900}, {50.0, 0.0011, -2.4900}, 4.7461},
    {{50.0, 2.5, 0.0}, {50.0, 0.0, -2.5}, 4.3065},
    {{50.0, 2.5, 0.0}, {73.0, 25.0, -18.0}, 27.1492},
    {{50.0, 2.5, 0.0}, {61.0, -5.0, 29.0}, 22.8977},
    {{50.0, 2.5, 0.0}, {56.0, -27.0, -3.0}, 31.9030},
    {{50.0, 2.5, 0.0}, {58.0, 24.0, 15.0}, 19.4535},
    {{50.0, 2.5, 0.0}, {50.0, 3.1736, 0.5854}, 1.0000},
    {{50.0, 2.5, 0.0}, {50.0, 3.2972, 0.0}, 1.0000},
    {{50.0, 2.5, 0.0}, {50.0, 1.8634, 0.5757}, 1.0000},
    {{50.0, 2.5, 0.0}, {50.0, 3.2592, 0.3350}, 1.0000},
    {{60.2574, -34.0099, 36.2677}, {60.4626, -34.1751, 39.4387}, 1.2644},
    {{63.0109, -31.0961, -5.8663}, {62.8187, -29.7946, -4.0864}, 1.2630},
    {{61.2901, 3.7196, -5.3901}, {61.4292, 2.2480, -4.9620}, 1.8731},
    {{35.0831, -44.1164, 3.7933}, {35.0232, -40.0716, 1.5901}, 1.8645},
    {{22.7233, 20.0904, -46.6940}, {23.0331, 14.9730, -42.5619}, 2.0373},
    {{36.4612, 47.8580, 18.3852}, {36.2715, 50.5065, 21.2231}, 1.4146},
    {{90.8027, -2.0831, 1.4410}, {91.1528, -1.6435, 0.0447}, 1.4441},
    {{90.9257, -0.5406, -0.9208}, {88.6381, -0.8985, -0.7239}, 1.5381},
    {{6.7747, -0.2908, -2.4247}, {5.8714, -0.0985, -2.2286}, 0.6377},
    {{2.0776, 0.0795, -1.1350}, {0.9033, -0.0636, -0.5514}, 0.9082},
};

TEST(Colour, Ciede2000MatchesSharmaWuDalalTable1BothWays) {
  int row = 0;
  for (const Pair& p : kSharma) {
    ++row;
    EXPECT_NEAR(ciede2000(p.x, p.y), p.deltaE, 5e-5) << "pair " << row;
    EXPECT_NEAR(ciede2000(p.y, p.x), p.deltaE, 5e-5) << "pair " << row << " swapped";
    EXPECT_EQ(ciede2000(p.x, p.x), 0.0) << "pair " << row;
  }
}

TEST(Colour, WhiteBlackAndGreyLandWhereCielabPutsThem) {
  const Lab white = labFromLinearSrgb({1.0, 1.0, 1.0}), black = labFromLinearSrgb({0, 0, 0});
  EXPECT_NEAR(white.L, 100.0, 1e-9);
  EXPECT_NEAR(white.a, 0.0, 1e-9);
  EXPECT_NEAR(white.b, 0.0, 1e-9);
  EXPECT_EQ(black.L, 0.0);
  // 18 % grey is L* 49.5 (CIE 15:2004's formula); sRGB's middle code 0.5 is linear 0.214.
  EXPECT_NEAR(labFromLinearSrgb(glm::dvec3(0.18)).L, 49.496, 1e-3);
  EXPECT_NEAR(srgbDecode(0.5), 0.21404, 1e-5);
  EXPECT_NEAR(srgbEncode(srgbDecode(0.5)), 0.5, 1e-12);
  // Pure sRGB red: L* 53.24, a* 80.09, b* 67.20 as usually published (from the matrix to more
  // digits; the standard's four give b* 67.22).
  const Lab red = labFromLinearSrgb({1.0, 0.0, 0.0});
  EXPECT_NEAR(red.L, 53.24, 0.01);
  EXPECT_NEAR(red.a, 80.09, 0.02);
  EXPECT_NEAR(red.b, 67.20, 0.05);
}

TEST(Colour, HighDynamicRangeIsToneMappedKeepingHue) {
  // Radiance 1 (grey) shows as half of white; a sun of 2000 as (nearly) white; the ratio of
  // channels stays until one clips.
  EXPECT_NEAR(displayColour(glm::dvec3(1.0), true).g, 0.5, 1e-12);
  EXPECT_NEAR(displayColour(glm::dvec3(2000.0), true).r, 1.0, 1e-3);
  const glm::dvec3 sky = displayColour({0.2, 0.4, 0.8}, true);
  EXPECT_NEAR(sky.b / sky.r, 4.0, 1e-12);
  // Equal radiances look equal; twice the radiance of a dim patch looks different.
  EXPECT_EQ(viewerDeltaE({0.3, 0.3, 0.3}, {0.3, 0.3, 0.3}, true), 0.0);
  EXPECT_GT(viewerDeltaE({0.1, 0.1, 0.1}, {0.2, 0.2, 0.2}, true), 5.0);
  // A window of 25 and one of 50 both look almost white: the tone map hides it.
  EXPECT_LT(viewerDeltaE(glm::dvec3(25.0), glm::dvec3(50.0), true), 2.0);
  // Low dynamic range: codes clipped to [0, 1] and decoded; NaN and below 0 show as black.
  EXPECT_EQ(displayColour({1.5, -1.0, NAN}, false), glm::dvec3(1.0, 0.0, 0.0));
  EXPECT_EQ(displayColour({NAN, NAN, NAN}, true), glm::dvec3(0.0));
  EXPECT_EQ(displayColour(glm::dvec3(INFINITY), true), glm::dvec3(1.0));
}

}  // namespace
}  // namespace envmap
