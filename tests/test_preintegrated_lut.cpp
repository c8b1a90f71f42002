// Penner & Borshukov's pre-integrated skin LUT, from the same six Gaussians as the blur: flat
// skin gives back Lambert, wrap grows with curvature, red reaches farther than blue, and every
// texel is a fraction of the light that arrived.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "passes/preintegrated_lut.hpp"
#include "scene/skin_profile.hpp"

namespace skin {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr PreintegratedProfile kLine = PreintegratedProfile::kLineIntegrated;
constexpr PreintegratedProfile kRadial = PreintegratedProfile::kRadial;

const PreintegratedLut& lut() {
  static const PreintegratedLut table = buildPreintegratedLut();
  return table;
}

TEST(PreintegratedLut, HasTheRequestedShapeAndRowMapping) {
  EXPECT_EQ(lut().width, 256);
  EXPECT_EQ(lut().height, 64);
  EXPECT_EQ(lut().rgba.size(), 256u * 64u * 4u);
  EXPECT_DOUBLE_EQ(lut().curvatureAt(0), 1.0 / 100.0);  // flattest row: r = 100 mm
  EXPECT_DOUBLE_EQ(lut().curvatureAt(63), 1.0);         // most curved row: r = 1 mm
  EXPECT_NEAR(lut().nDotLAt(0), -1.0 + 1.0 / 256.0, 1e-12);
  EXPECT_NEAR(lut().nDotLAt(255), 1.0 - 1.0 / 256.0, 1e-12);
}

TEST(PreintegratedLut, FlatSkinGivesBackLambert) {
  // r → ∞: either kernel is a delta on the scale of the ring, D(θ) = max(cos θ, 0).
  for (PreintegratedProfile profile : {kLine, kRadial}) {
    for (int deg = 0; deg <= 180; deg += 5) {
      const double c = std::cos(deg * kPi / 180.0);
      const glm::dvec3 d = preintegratedDiffuse(c, 1e5, 256, profile);
      for (int ch = 0; ch < 3; ++ch) {
        EXPECT_NEAR(d[ch], std::max(c, 0.0), 2e-4) << deg << " " << ch << " " << int(profile);
      }
    }
  }
  // The table's flattest row (r = 100 mm) is within 2% of Lambert everywhere.
  for (int x = 0; x < lut().width; ++x) {
    const glm::vec3 t = lut().texel(x, 0);
    for (int ch = 0; ch < 3; ++ch) {
      EXPECT_NEAR(t[ch], std::max(lut().nDotLAt(x), 0.0), 0.02) << x << " " << ch;
    }
  }
}

TEST(PreintegratedLut, EveryChannelIsAFractionOfTheLight) {
  for (float v : lut().rgba) {
    ASSERT_TRUE(std::isfinite(v));
    ASSERT_GE(v, 0.0f);
    ASSERT_LE(v, 1.0f);
  }
}

TEST(PreintegratedLut, TerminatorWrapOfBothKernels) {
  // N·L = 0 on a 10 mm ring. An independent midpoint sum over the whole circle (2·10⁵ points,
  // Python, no truncation) gives red 0.03561 line-integrated and 0.009793 radial; green 0.00825
  // and 0.00519; blue 0.00530 and 0.00412. The radial kernel under-weights the wide red lobes.
  const glm::dvec3 line = preintegratedDiffuse(0.0, 10.0, 256, kLine);
  const glm::dvec3 radial = preintegratedDiffuse(0.0, 10.0, 256, kRadial);
  EXPECT_NEAR(line.r, 0.03561, 2e-4);
  EXPECT_NEAR(radial.r, 0.009793, 1e-4);
  EXPECT_NEAR(line.g, 0.00825, 1e-4);
  EXPECT_NEAR(radial.g, 0.00519, 1e-4);
  EXPECT_NEAR(line.b, 0.00530, 1e-4);
  EXPECT_NEAR(radial.b, 0.00412, 1e-4);
}

// D of the full 2-D profile R over a cylinder of radius r, brute force: the surface unrolled,
// a point at arc length s around and z along, its distance to the receiver (s = 0, z = 0) the
// chord in the cross-section combined with z, lit by max(cos(θ + s/r), 0). Midpoint sums on an
// h = 0.025 mm grid (under a third of the narrowest σ, 0.08 mm), z out to ±6 of the widest σ.
std::vector<glm::dvec3> cylinderDiffuse(double radius_mm, const std::vector<double>& n_dot_ls) {
  const double h_mm = 0.025;
  const double z_max_mm = 6.0 * std::sqrt(7.41);
  const int s_steps = static_cast<int>(std::ceil(2.0 * kPi * radius_mm / h_mm));
  const double hs_mm = 2.0 * kPi * radius_mm / s_steps;
  const int z_steps = static_cast<int>(std::ceil(2.0 * z_max_mm / h_mm));
  const double hz_mm = 2.0 * z_max_mm / z_steps;
  std::vector<glm::dvec3> lit(n_dot_ls.size(), glm::dvec3(0.0));
  glm::dvec3 total(0.0);
  for (int i = 0; i < s_steps; ++i) {
    const double angle = -kPi + (i + 0.5) * hs_mm / radius_mm;
    const double chord_mm = 2.0 * radius_mm * std::sin(0.5 * angle);
    glm::dvec3 column(0.0);  // ∫ R dz at this s
    for (int j = 0; j < z_steps; ++j) {
      const double z_mm = -z_max_mm + (j + 0.5) * hz_mm;
      column += skinProfile(std::sqrt(chord_mm * chord_mm + z_mm * z_mm));
    }
    total += column;
    for (std::size_t k = 0; k < n_dot_ls.size(); ++k) {
      lit[k] += column * std::max(std::cos(std::acos(n_dot_ls[k]) + angle), 0.0);
    }
  }
  for (glm::dvec3& d : lit) d /= total;
  return lit;
}

TEST(PreintegratedLut, LineIntegratedIsTheProfileOverACylinder) {
  // The reason for the line-integrated kernel: on a cylinder it is the 2-D profile R, not an
  // approximation of it (within 4e-5 when this was written: the 6σ cutoff and the kink of
  // max(cos, 0)). The radial kernel misses red at the terminator by 0.026 (r = 10 mm) and
  // 0.051 (r = 5 mm).
  const std::vector<double> n_dot_ls = {-0.3, -0.1, 0.0, 0.2, 0.6, 1.0};
  for (double radius_mm : {10.0, 5.0}) {
    const std::vector<glm::dvec3> brute = cylinderDiffuse(radius_mm, n_dot_ls);
    for (std::size_t k = 0; k < n_dot_ls.size(); ++k) {
      const glm::dvec3 line = preintegratedDiffuse(n_dot_ls[k], radius_mm, 256, kLine);
      for (int ch = 0; ch < 3; ++ch) {
        EXPECT_NEAR(line[ch], brute[k][ch], 1e-4)
            << "r = " << radius_mm << " mm, N.L = " << n_dot_ls[k] << ", channel " << ch;
      }
    }
    const double radial_red = preintegratedDiffuse(0.0, radius_mm, 256, kRadial).r;
    EXPECT_GT(brute[2].r - radial_red, 0.015) << "r = " << radius_mm << " mm";
  }
}

TEST(PreintegratedLut, MonotoneInTheAngle) {
  // More light never arrives when the light turns away: D grows with N·L along every row.
  for (int y = 0; y < lut().height; ++y) {
    for (int x = 1; x < lut().width; ++x) {
      const glm::vec3 a = lut().texel(x - 1, y), b = lut().texel(x, y);
      for (int ch = 0; ch < 3; ++ch) ASSERT_LE(a[ch], b[ch] + 1e-6f) << x << " " << y << " " << ch;
    }
  }
}

TEST(PreintegratedLut, RedScattersWiderThanBlue) {
  // At the terminator (θ = 90°) only light that travelled round the ring arrives: red, with
  // the widest Gaussians, brings more of it than blue on every row.
  for (int y = 0; y < lut().height; ++y) {
    const double r_mm = 1.0 / lut().curvatureAt(y);
    const glm::dvec3 d = preintegratedDiffuse(0.0, r_mm);
    EXPECT_GT(d.r, d.b) << "r = " << r_mm << " mm";
    EXPECT_GT(d.r, d.g) << "r = " << r_mm << " mm";
  }
  // On a 2 mm ring (a nostril's rim) red brings more than twice blue's light to the
  // terminator: 0.155 against 0.027 line-integrated, 0.047 against 0.021 radial when this was
  // written.
  for (PreintegratedProfile profile : {kLine, kRadial}) {
    const glm::dvec3 rim = preintegratedDiffuse(0.0, 2.0, 256, profile);
    EXPECT_GT(rim.r, 2.0 * rim.b) << int(profile);
  }
}

TEST(PreintegratedLut, CurvedSkinLightsPastTheTerminator) {
  // Behind the terminator (N·L = −0.2) a 1 mm ring (an ear's rim) still gets red light
  // (0.168 line-integrated, 0.039 radial when this was written); flat skin gets none.
  for (PreintegratedProfile profile : {kLine, kRadial}) {
    EXPECT_GT(preintegratedDiffuse(-0.2, 1.0, 256, profile).r, 0.02) << int(profile);
    EXPECT_LT(preintegratedDiffuse(-0.2, 1e5, 256, profile).r, 1e-6) << int(profile);
    // Wrap grows with curvature.
    EXPECT_GT(preintegratedDiffuse(0.0, 2.0, 256, profile).r,
              preintegratedDiffuse(0.0, 20.0, 256, profile).r)
        << int(profile);
  }
}

TEST(PreintegratedLut, IntegrationHasConverged) {
  // Eight times the default points changes no texel by more than a thousandth.
  for (PreintegratedProfile profile : {kLine, kRadial}) {
    for (double r : {1.0, 3.0, 10.0, 100.0}) {
      for (double nl : {-0.5, -0.1, 0.0, 0.3, 1.0}) {
        const glm::dvec3 a =
            preintegratedDiffuse(nl, r, PreintegratedLutOptions{}.steps_per_gaussian, profile);
        const glm::dvec3 b = preintegratedDiffuse(nl, r, 1024, profile);
        for (int ch = 0; ch < 3; ++ch) EXPECT_NEAR(a[ch], b[ch], 1e-3) << r << " " << nl;
      }
    }
  }
}

TEST(PreintegratedLut, EncodesToRgba8AndHalfFloat) {
  const std::vector<std::uint8_t> bytes = lut().toRgba8();
  const std::vector<std::uint16_t> halves = lut().toRgba16f();
  ASSERT_EQ(bytes.size(), lut().rgba.size());
  ASSERT_EQ(halves.size(), lut().rgba.size());
  const std::size_t last = lut().rgba.size() - 4;  // the last texel: r = 1 mm, N·L ≈ 1
  EXPECT_EQ(bytes[3], 255);                        // alpha
  EXPECT_EQ(halves[3], 0x3c00);                    // 1.0
  EXPECT_EQ(bytes[last], std::lround(lut().rgba[last] * 255.0f));
}

TEST(PreintegratedLut, HalfFloatRoundsToNearestEven) {
  EXPECT_EQ(floatToHalf(0.0f), 0x0000);
  EXPECT_EQ(floatToHalf(-0.0f), 0x8000);
  EXPECT_EQ(floatToHalf(1.0f), 0x3c00);
  EXPECT_EQ(floatToHalf(0.5f), 0x3800);
  EXPECT_EQ(floatToHalf(-2.0f), 0xc000);
  EXPECT_EQ(floatToHalf(65504.0f), 0x7bff);                             // largest half
  EXPECT_EQ(floatToHalf(1e6f), 0x7c00);                                 // overflow to +Inf
  EXPECT_EQ(floatToHalf(std::ldexp(1.0f, -24)), 0x0001);                // smallest subnormal
  EXPECT_EQ(floatToHalf(std::ldexp(1.0f, -26)), 0x0000);                // below half of it: zero
  EXPECT_EQ(floatToHalf(1.0f + std::ldexp(1.0f, -11)), 0x3c00);         // tie: to even
  EXPECT_EQ(floatToHalf(1.0f + 3.0f * std::ldexp(1.0f, -11)), 0x3c02);  // tie: to even
  EXPECT_EQ(floatToHalf(std::nanf("")) & 0x7c00, 0x7c00);
  EXPECT_NE(floatToHalf(std::nanf("")) & 0x03ff, 0);
}

TEST(PreintegratedLut, RefusesBadOptions) {
  PreintegratedLutOptions o;
  o.nl_size = 1;
  EXPECT_THROW(buildPreintegratedLut(o), std::invalid_argument);
  o = {};
  o.min_radius_mm = 0.0;
  EXPECT_THROW(buildPreintegratedLut(o), std::invalid_argument);
  o = {};
  o.max_radius_mm = 0.5;  // below min_radius_mm
  EXPECT_THROW(buildPreintegratedLut(o), std::invalid_argument);
}

}  // namespace
}  // namespace skin
