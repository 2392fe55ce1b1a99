// The colour a viewer sees, and how far apart two colours look: the scene's colour error on a
// user's map (scenes.hpp). The choice, and why:
//   display     a viewer sees a display, not radiance: a high-dynamic-range map (EXR, HDR) is
//               linear and tone-mapped by the global operator of Reinhard, Stark, Shirley and
//               Ferwerda, "Photographic Tone Reproduction for Digital Images" (SIGGRAPH 2002),
//               eq. 3, L_d = L / (1 + L) on the luminance at exposure 1 (radiance 1 shows as
//               half of white), hue kept (each channel times L_d / L, then clipped to 1); a
//               low-dynamic-range map (PNG, JPEG) holds display codes already (sRGB encoded,
//               as read), clipped to [0, 1].
//   colour      the display's sRGB (IEC 61966-2-1:1999): decoded c <= 0.04045 ? c / 12.92 :
//               ((c + 0.055) / 1.055)^2.4, to CIE XYZ by the standard's matrix (D65), to
//               CIELAB (CIE 15:2004 §8.2.1) with the white the matrix gives to (1, 1, 1).
//   difference  CIEDE2000 (CIE 142-2001; the formulas as Sharma, Wu and Dalal write them,
//               "The CIEDE2000 Color-Difference Formula: Implementation Notes, Supplementary
//               Test Data, and Mathematical Observations", Color Res. Appl. 30(1), 2005, eqs.
//               1-17, k_L = k_C = k_H = 1): the CIE's recommended difference, about 1 where
//               two patches side by side begin to look different. Luminance alone (the other
//               choice for HDR) misses a wrong hue, the error a wrong face shows.
#pragma once

#include <glm/vec3.hpp>

namespace envmap {

struct Lab {
  double L = 0.0, a = 0.0, b = 0.0;
};

double srgbDecode(double code);                // IEC 61966-2-1: display code to linear
double srgbEncode(double linear);              // and back
Lab labFromLinearSrgb(const glm::dvec3& rgb);  // linear sRGB (D65) to CIELAB
// The display colour a map's value shows as (linear sRGB in [0, 1]): tone-mapped if the map
// is high dynamic range, else decoded from its sRGB codes.
glm::dvec3 displayColour(const glm::dvec3& value, bool highDynamicRange);
// CIEDE2000 between two colours.
double ciede2000(const Lab& x, const Lab& y);
// What a viewer sees between two of a map's values: CIEDE2000 of their display colours.
double viewerDeltaE(const glm::dvec3& a, const glm::dvec3& b, bool highDynamicRange);

}  // namespace envmap
