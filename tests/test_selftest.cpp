// `skinrender selftest` (issue 17, item 5): on this platform it passes, says so in one line per
// check and a summary, writes a JUnit report CI can read, refuses bad options with one line and
// exit code 2; and every check fails when its expectation is wrong, so a pass means something.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "gl_test_env.hpp"
#include "selftest/check_result.hpp"
#include "selftest/junit_report.hpp"
#include "selftest/selftest_checks.hpp"
#include "skinrender_child.hpp"

namespace skin {
namespace {

std::string platformUnderTest() {
  const char* p = std::getenv("SKIN_TEST_PLATFORM");
  return p ? p : "egl";
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

std::size_t occurrences(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

class SelftestCommand : public test::GlTest {};

TEST_F(SelftestCommand, PassesOnThisPlatformWithOneLinePerCheckAndAJunitReport) {
  const std::string junit = ::testing::TempDir() + "selftest-" + platformUnderTest() + "-" +
                            std::to_string(::getpid()) + ".xml";
  const test::ChildRun run =
      test::runSkinrender({"selftest", "--platform", platformUnderTest(), "--junit", junit}, 120.0);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const std::regex check_line(
      R"(^(PASS|FAIL) ([a-z0-9-]+) error=(\S+) tolerance=(\S+) \[[^\]]+\].*$)");
  const std::regex summary(R"(^(\d+) passed, (\d+) failed$)");
  int checks = 0, passes = 0;
  std::smatch m;
  std::string summary_line;
  for (const std::string& line : lines(run.output)) {
    if (std::regex_match(line, m, check_line)) {
      ++checks;
      passes += m[1] == "PASS";
    } else if (std::regex_match(line, summary)) {
      summary_line = line;
    }
  }
  EXPECT_EQ(checks, 6) << run.output;  // culling has two bounds
  EXPECT_EQ(passes, checks) << run.output;
  EXPECT_EQ(summary_line, std::to_string(checks) + " passed, 0 failed") << run.output;
  EXPECT_NE(run.output.find("GL_RENDERER"), std::string::npos);
  EXPECT_NE(run.output.find("light-map-path"), std::string::npos);
  // Each check names the light-map format it ran with, the selected one first.
  EXPECT_NE(run.output.find("selected RGBA"), std::string::npos) << run.output;
  std::printf("%s (%.1f s)\n", run.output.c_str(), run.wall_s);
  // Its time is printed, not asserted: this suite also runs under ASan on a shared 2-core box.

  const std::string xml = readFile(junit);
  ASSERT_FALSE(xml.empty()) << junit;
  EXPECT_EQ(xml.rfind("<?xml version=\"1.0\"", 0), 0u);
  EXPECT_EQ(occurrences(xml, "<testcase "), static_cast<std::size_t>(checks));
  EXPECT_EQ(occurrences(xml, "<failure"), 0u);
  EXPECT_EQ(occurrences(xml, "<testsuite "), 1u);
  EXPECT_NE(xml.find("tests=\"" + std::to_string(checks) + "\" failures=\"0\""), std::string::npos);
  EXPECT_NE(xml.find("</testsuites>"), std::string::npos);
  // No failure elements, so every testcase is self-closing.
  EXPECT_EQ(occurrences(xml, "</testcase>"), 0u);
  std::remove(junit.c_str());
}

TEST_F(SelftestCommand, BadOptionsExitTwoWithOneLine) {
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"selftest", "--no-such-option"},
        std::vector<std::string>{"selftest", "--board", "no-such-board"},
        std::vector<std::string>{"selftest", "--preset", "no-such-preset"},
        std::vector<std::string>{"selftest", "--platform", "glx"}}) {
    const test::ChildRun run = test::runSkinrender(args, 20.0);
    EXPECT_EQ(run.exit_code, 2) << args.back() << ": " << run.output;
    const std::vector<std::string> out = lines(run.output);
    ASSERT_EQ(out.size(), 1u) << args.back() << ": " << run.output;
    EXPECT_EQ(out[0].rfind("skinrender: ", 0), 0u) << out[0];
  }
}

// --- Each check fails when its expectation is wrong ----------------------------------------

class SelftestChecks : public test::GlTest {
 protected:
  RenderSettings settings() const {
    RenderSettings s;  // generic-mesa's medium, as the CLI would resolve it, less MSAA
    s.light_map_size = 1024;
    s.blur_passes = 2;
    s.poisson_taps = 8;
    s.shadow_map_size = 2048;
    s.lod_medium_distance_m = 2.0f;
    s.lod_far_distance_m = 6.0f;
    s.lod_medium_blur_passes = 1;
    return s;
  }
};

TEST_F(SelftestChecks, LambertSpherePassesAndFailsWithAWrongFormula) {
  const CheckResult right = checkLambertSphere(caps(), settings());
  EXPECT_TRUE(right.passed()) << checkLine(right);
  // 5% too bright, and half-Lambert wrap: both far outside 1% relative L2.
  const CheckResult bright = checkLambertSphere(
      caps(), settings(), [](const glm::dvec3& n, const glm::dvec3& a, const DirectionalLight& l) {
        return 1.05 * lambertDiffuse(n, a, l);
      });
  EXPECT_FALSE(bright.passed()) << checkLine(bright);
  EXPECT_NEAR(bright.error, 0.05 / 1.05, 0.01);
  const CheckResult wrapped = checkLambertSphere(
      caps(), settings(), [](const glm::dvec3& n, const glm::dvec3& a, const DirectionalLight& l) {
        const double w = 0.5 + 0.5 * glm::dot(n, glm::normalize(glm::dvec3(l.direction)));
        return a * w * w;
      });
  EXPECT_FALSE(wrapped.passed()) << checkLine(wrapped);
  EXPECT_EQ(checkLine(wrapped).rfind("FAIL lambert-sphere error=", 0), 0u);
  std::printf("%s\n%s\n%s\n", checkLine(right).c_str(), checkLine(bright).c_str(),
              checkLine(wrapped).c_str());
}

// A board whose GPU renders no float targets: the capabilities say so, the renderer picks RGBA8
// light maps, and the checks that read linear images read 8-bit ones instead.
TEST_F(SelftestChecks, WithoutFloatTargetsTheEightBitPathsPassAndStillFail) {
  GlCapabilities no_float = caps();
  no_float.half_float_render_targets = false;
  no_float.float_render_targets = false;
  const CheckResult lambert = checkLambertSphere(no_float, settings());
  EXPECT_TRUE(lambert.passed()) << checkLine(lambert);
  EXPECT_NE(lambert.detail.find("8-bit image"), std::string::npos) << checkLine(lambert);
  const CheckResult bright =
      checkLambertSphere(no_float, settings(),
                         [](const glm::dvec3& n, const glm::dvec3& a, const DirectionalLight& l) {
                           return 1.05 * lambertDiffuse(n, a, l);
                         });
  EXPECT_FALSE(bright.passed()) << checkLine(bright);
  const CheckResult path = checkLightMapPath(no_float, settings());
  std::printf("%s\n%s\n%s\n", checkLine(lambert).c_str(), checkLine(bright).c_str(),
              checkLine(path).c_str());
  EXPECT_TRUE(path.passed()) << checkLine(path);
  EXPECT_NE(path.detail.find("selected RGBA8"), std::string::npos) << checkLine(path);
}

TEST_F(SelftestChecks, SlabEdgePassesAndFailsWithAWrongEdgeResponse) {
  // One render, judged against the physics and two wrong responses.
  const SlabEdgeMeasurement slab = measureSlabShadowEdge(caps(), settings());
  ASSERT_TRUE(slab.shadow) << slab.detail;
  const CheckResult right = judgeSlabShadowEdge(slab);
  EXPECT_TRUE(right.passed()) << checkLine(right);
  // No scattering at all: the edge is only as wide as the shadow filter.
  const CheckResult hard =
      judgeSlabShadowEdge(slab, [](double x) { return glm::dvec3(x > 0.0 ? 1.0 : 0.0); });
  EXPECT_FALSE(hard.passed()) << checkLine(hard);
  // Skin that scatters 30% further than the profile says.
  const CheckResult wide =
      judgeSlabShadowEdge(slab, [](double x) { return skinEdgeStepResponse(x / 1.3); });
  EXPECT_FALSE(wide.passed()) << checkLine(wide);
  std::printf("%s\n%s\n%s\n", checkLine(right).c_str(), checkLine(hard).c_str(),
              checkLine(wide).c_str());
  // Nothing measured never passes.
  EXPECT_FALSE(judgeSlabShadowEdge(SlabEdgeMeasurement{}).passed());
}

TEST(SelftestJudges, CullingBoundsFailOnAPerturbedFrame) {
  const std::vector<std::uint8_t> frame(200 * 120 * 4, 100);
  for (const CheckResult& c : judgeCulledAgainstUnculled(frame, frame, "")) {
    EXPECT_TRUE(c.passed()) << checkLine(c);
    EXPECT_EQ(c.error, 0.0);
  }
  // 30 values off by 7 levels: the mean stays below 0.1, the outliers do not.
  std::vector<std::uint8_t> spots = frame;
  for (int i = 0; i < 30; ++i) spots[static_cast<std::size_t>(i) * 997] += 7;
  const std::vector<CheckResult> spotted = judgeCulledAgainstUnculled(spots, frame, "");
  ASSERT_EQ(spotted.size(), 2u);
  EXPECT_TRUE(spotted[0].passed()) << checkLine(spotted[0]);
  EXPECT_FALSE(spotted[1].passed()) << checkLine(spotted[1]);
  EXPECT_EQ(spotted[1].error, 30.0);
  // Everything one level off: no outlier, but the mean is 1.
  std::vector<std::uint8_t> shifted = frame;
  for (std::uint8_t& v : shifted) ++v;
  const std::vector<CheckResult> dim = judgeCulledAgainstUnculled(shifted, frame, "");
  EXPECT_FALSE(dim[0].passed()) << checkLine(dim[0]);
  EXPECT_TRUE(dim[1].passed()) << checkLine(dim[1]);
  // Nothing to compare is a failure, not a pass.
  EXPECT_FALSE(judgeCulledAgainstUnculled({}, {}, "")[0].passed());
}

TEST(SelftestJudges, ReuseMustBeByteForByteAndActuallyReused) {
  const std::vector<std::uint8_t> frame(64, 50);
  EXPECT_TRUE(judgeReuse(frame, frame, true, "").passed());
  std::vector<std::uint8_t> one_off = frame;
  one_off[17] = 51;
  const CheckResult off = judgeReuse(one_off, frame, true, "");
  EXPECT_FALSE(off.passed());
  EXPECT_EQ(off.error, 1.0);
  const CheckResult not_reused = judgeReuse(frame, frame, false, "");
  EXPECT_FALSE(not_reused.passed());
  EXPECT_NE(checkLine(not_reused).find("did not reuse"), std::string::npos);
}

TEST(SelftestJudges, LightMapPathsMustAgreeWithinOneAndAHalfLevels) {
  const std::vector<std::uint8_t> frame(64, 50);
  std::vector<std::uint8_t> near = frame, far = frame;
  for (std::uint8_t& v : near) v += 1;
  for (std::uint8_t& v : far) v += 2;
  EXPECT_TRUE(judgeLightMapPaths(near, frame, "").passed());
  EXPECT_FALSE(judgeLightMapPaths(far, frame, "").passed());
}

TEST(SelftestReport, LineAndJunitCarryTheMeasuredErrorAndTolerance) {
  const CheckResult pass = judged("a-check", 0.004, 0.01, Bound::kBelow, "relative L2", "x");
  const CheckResult fail = judged("b-check", 0.25, 0.1, Bound::kAtMost, "ratio", "<&\"'>");
  const CheckResult nan = judged("c-check", std::nan(""), 0.1, Bound::kAtMost, "ratio");
  EXPECT_EQ(checkLine(pass),
            "PASS a-check error=0.004 tolerance=0.01 [relative L2] (error must be below the "
            "tolerance; x)");
  EXPECT_EQ(checkLine(fail), "FAIL b-check error=0.25 tolerance=0.1 [ratio] (<&\"'>)");
  EXPECT_FALSE(nan.passed());
  // At the bound: strict fails, at-most passes.
  EXPECT_FALSE(judged("d", 0.1, 0.1, Bound::kBelow, "u").passed());
  EXPECT_TRUE(judged("d", 0.1, 0.1, Bound::kAtMost, "u").passed());

  JunitSuite suite;
  suite.properties = {{"gl_renderer", "llvmpipe <x>"}};
  const std::string xml = junitXml(suite, {pass, fail, nan});
  EXPECT_EQ(occurrences(xml, "<testcase "), 3u);
  EXPECT_EQ(occurrences(xml, "<failure "), 2u);
  EXPECT_NE(xml.find("tests=\"3\" failures=\"2\""), std::string::npos);
  EXPECT_NE(xml.find("message=\"FAIL b-check error=0.25 tolerance=0.1 [ratio] "
                     "(&lt;&amp;&quot;&apos;&gt;)\""),
            std::string::npos)
      << xml;
  EXPECT_NE(xml.find("value=\"llvmpipe &lt;x&gt;\""), std::string::npos);
  EXPECT_EQ(xml.find("<&"), std::string::npos);
}

}  // namespace
}  // namespace skin
