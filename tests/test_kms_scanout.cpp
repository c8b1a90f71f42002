// Framebuffers with modifiers, flips paced on the fake's 60 Hz vblank clock, DRM master lost at
// the first SetCrtc, and unplug/replug, through the fake DRM (tests/fakes/fake_drm.*).
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "fake_drm.hpp"
#include "platform/kms_scanout.hpp"

namespace skin {
namespace {

using fake_drm::FakeDrm;

// fourcc_mod_code(BROADCOM, 6): DRM_FORMAT_MOD_BROADCOM_UIF, v3d's tiled scanout layout.
constexpr std::uint64_t kBroadcomUif = (0x07ull << 56) | 6;

KmsCard selectOn(FakeDrm& drm) {
  return selectKmsCard(drm, {}, [](const std::string&) {});
}

DrmBufferInfo buffer1080(std::uint64_t modifier, int planes = 1) {
  DrmBufferInfo b;
  b.width = 1920;
  b.height = 1080;
  b.modifier = modifier;
  b.planes = planes;
  for (int i = 0; i < planes; ++i) {
    b.handles[i] = 11 + static_cast<std::uint32_t>(i);
    b.strides[i] = 7680 / (i + 1);
    b.offsets[i] = i == 0 ? 0 : 8294400;
  }
  return b;
}

TEST(KmsFramebufferTest, TiledBufferGoesThroughAddFB2WithModifiersPerPlane) {
  FakeDrm drm(fake_drm::raspberryPi4());
  const KmsCard card = selectOn(drm);
  const std::uint32_t fb = createFramebuffer(drm, card.fd, buffer1080(kBroadcomUif, 2));
  EXPECT_NE(fb, 0u);
  ASSERT_EQ(drm.framebuffer_calls.size(), 1u);
  const fake_drm::FramebufferCall& call = drm.framebuffer_calls[0];
  EXPECT_EQ(call.call, "AddFB2WithModifiers");
  EXPECT_EQ(call.buffer.modifier, kBroadcomUif);
  EXPECT_EQ(call.buffer.planes, 2);
  EXPECT_EQ(call.buffer.handles[1], 12u);
  EXPECT_EQ(call.buffer.strides[1], 3840u);
  EXPECT_EQ(call.buffer.offsets[1], 8294400u);
}

TEST(KmsFramebufferTest, InvalidModifierUsesThePlainCall) {
  FakeDrm drm(fake_drm::raspberryPi4());
  const KmsCard card = selectOn(drm);
  createFramebuffer(drm, card.fd, buffer1080(kDrmFormatModInvalid));
  ASSERT_EQ(drm.framebuffer_calls.size(), 1u);
  EXPECT_EQ(drm.framebuffer_calls[0].call, "AddFB2");
}

TEST(KmsFramebufferTest, TiledBufferRefusedReportsThatErrnoAndNoFallback) {
  std::vector<fake_drm::Card> cards = fake_drm::raspberryPi4();
  cards[1].modifiers = false;
  FakeDrm drm(cards);
  const KmsCard card = selectOn(drm);
  try {
    createFramebuffer(drm, card.fd, buffer1080(kBroadcomUif));
    FAIL();
  } catch (const PlatformError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind("drmModeAddFB2WithModifiers(1920x1080, 1 plane(s), modifier "
                         "0x0700000000000006) failed: EINVAL",
                         0),
              0u)
        << what;
  }
  EXPECT_EQ(drm.framebuffer_calls.size(), 1u) << "a tiled buffer is never added as linear";
}

TEST(KmsFramebufferTest, LegacyFallbackKeepsTheFirstErrnoFirst) {
  std::vector<fake_drm::Card> cards = fake_drm::raspberryPi4();
  cards[1].add_fb2_errno = ENOTSUP;
  cards[1].add_fb_legacy_errno = EINVAL;
  FakeDrm drm(cards);
  const KmsCard card = selectOn(drm);
  try {
    createFramebuffer(drm, card.fd, buffer1080(kDrmFormatModInvalid));
    FAIL();
  } catch (const PlatformError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.find("drmModeAddFB2("), 0u) << what;
    EXPECT_LT(what.find("EOPNOTSUPP"), what.find("drmModeAddFB: EINVAL")) << what;
  }
  cards[1].add_fb_legacy_errno = 0;
  FakeDrm old_driver(cards);
  const KmsCard old_card = selectOn(old_driver);
  EXPECT_NE(createFramebuffer(old_driver, old_card.fd, buffer1080(kDrmFormatModInvalid)), 0u);
  EXPECT_EQ(old_driver.framebuffer_calls.back().call, "AddFB");
}

TEST(KmsPacingTest, VblanksPerFrame) {
  EXPECT_EQ(vblanksPerFrame(60, 30), 2);
  EXPECT_EQ(vblanksPerFrame(60, 60), 1);
  EXPECT_EQ(vblanksPerFrame(60, 24), 3);  // round(2.5) = 3: 20 flips a second
  EXPECT_EQ(vblanksPerFrame(50, 30), 2);  // round(1.67)
  EXPECT_EQ(vblanksPerFrame(60, 120), 1);
  EXPECT_EQ(vblanksPerFrame(60, 0), 1);
}

struct PacedRun {
  int flips_in_second = 0;
  double interval_ms = 0.0;
  double wait_ms = 0.0;
};

// Renders (advances the fake clock by render_ms) and shows, for 2 s of fake time; counts the
// flips whose kernel timestamp falls in the second second (after the first SetCrtc settles).
PacedRun runPaced(double target_fps, double render_ms) {
  FakeDrm drm(fake_drm::raspberryPi4());
  const KmsCard card = selectOn(drm);
  KmsScanout scanout(drm, card);
  scanout.setTargetFps(target_fps);
  PacedRun run;
  while (drm.now_us < 2000000) {
    drm.advanceUs(static_cast<std::int64_t>(render_ms * 1000.0));
    EXPECT_TRUE(scanout.show(600));
    if (drm.flip_times_us.size() > 2) {
      run.interval_ms = scanout.lastPresentIntervalMs();
      run.wait_ms = scanout.lastPresentWaitMs();
    }
  }
  for (std::int64_t t : drm.flip_times_us) run.flips_in_second += t >= 1000000 && t < 2000000;
  return run;
}

TEST(KmsPacingTest, Target30On60HzFlips30TimesASecond) {
  const PacedRun run = runPaced(30, 5.0);
  EXPECT_EQ(run.flips_in_second, 30);
  EXPECT_NEAR(run.interval_ms, 1000.0 / 30, 0.01);
  // What the frame loop must not count as rendering: the wait after the 5 ms render.
  EXPECT_NEAR(run.wait_ms, 1000.0 / 30 - 5.0, 0.01);
}

TEST(KmsPacingTest, SlowRenderStillHoldsTheBoardRate) {
  const PacedRun run = runPaced(30, 20.0);  // more than one refresh, less than two
  EXPECT_EQ(run.flips_in_second, 30);
  EXPECT_NEAR(run.wait_ms, 1000.0 / 30 - 20.0, 0.01);
}

TEST(KmsPacingTest, Target60FlipsEveryVblankAnd24EveryThird) {
  EXPECT_EQ(runPaced(60, 5.0).flips_in_second, 60);
  EXPECT_EQ(runPaced(24, 5.0).flips_in_second, 20);
}

TEST(KmsScanoutTest, FirstShowSetsTheCrtcAndDestructionRestoresIt) {
  FakeDrm drm(fake_drm::raspberryPi4());
  const KmsCard card = selectOn(drm);
  {
    KmsScanout scanout(drm, card);
    EXPECT_TRUE(scanout.show(600));
    EXPECT_EQ(drm.set_crtc_calls, 1);
    EXPECT_EQ(drm.last_set_crtc_fb, 600u);
    EXPECT_TRUE(scanout.show(601));
    EXPECT_EQ(drm.set_crtc_calls, 1) << "then page flips";
    EXPECT_EQ(drm.flip_times_us.size(), 1u);
  }
  EXPECT_EQ(drm.set_crtc_calls, 2);
  EXPECT_EQ(drm.last_set_crtc_fb, 7u) << "the console's framebuffer is back";
}

TEST(KmsScanoutTest, SetCrtcRefusedWithEaccesNamesTheHolder) {
  std::vector<fake_drm::Card> cards = fake_drm::raspberryPi4();
  cards[1].set_crtc_errno = EACCES;
  FakeDrm drm(cards);
  drm.processes = {"systemd", "plymouthd"};
  const KmsCard card = selectOn(drm);
  KmsScanout scanout(drm, card);
  try {
    scanout.show(600);
    FAIL();
  } catch (const KmsMasterError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("drmModeSetCrtc on /dev/dri/card1 (vc4) failed: EACCES"), std::string::npos)
        << what;
    EXPECT_NE(what.find("likely holder: plymouthd (the Plymouth boot splash)"), std::string::npos)
        << what;
  }
}

TEST(KmsScanoutTest, UnplugStopsPresentingAndReplugModesetsAgain) {
  FakeDrm drm(fake_drm::raspberryPi4());
  const KmsCard card = selectOn(drm);
  std::vector<std::string> log;
  KmsScanout scanout(drm, card, [&](const std::string& line) { log.push_back(line); });
  scanout.setTargetFps(30);
  drm.scheduleHotplug(1500000, "/dev/dri/card1", "HDMI-A-1", false);
  drm.scheduleHotplug(4200000, "/dev/dri/card1", "HDMI-A-1", true);
  int dropped = 0;
  std::int64_t first_drop_us = -1, back_us = -1;
  while (drm.now_us < 6000000) {
    drm.advanceUs(5000);
    const bool shown = scanout.show(600);
    if (!shown) {
      ++dropped;
      if (first_drop_us < 0) first_drop_us = drm.now_us;
    } else if (first_drop_us >= 0 && back_us < 0) {
      back_us = drm.now_us;
    }
  }
  EXPECT_EQ(drm.set_crtc_calls, 2) << "modeset again after the replug";
  EXPECT_GT(dropped, 0);
  EXPECT_LE(first_drop_us - 1500000, 1100000) << "noticed within a second (no udev needed)";
  EXPECT_GE(back_us, 4200000);
  EXPECT_LE(back_us - 4200000, 1100000) << "re-probed once a second";
  // While unplugged the loop kept about the board's rate by sleeping, not spinning.
  const double unplugged_s = static_cast<double>(back_us - first_drop_us) / 1e6;
  EXPECT_NEAR(dropped / unplugged_s, 1000.0 / (33 + 5), 3.0);
  ASSERT_EQ(log.size(), 2u);
  EXPECT_NE(log[0].find("HDMI-A-1 unplugged: stopped presenting"), std::string::npos) << log[0];
  EXPECT_NE(log[1].find("HDMI-A-1 is back (1920x1080@60 Hz)"), std::string::npos) << log[1];
  EXPECT_TRUE(scanout.displayConnected());
}

TEST(KmsScanoutTest, ReplugWithoutTheSurfaceSizeAsksForANewOutput) {
  FakeDrm drm(fake_drm::raspberryPi4());
  const KmsCard card = selectOn(drm);
  KmsScanout scanout(drm, card);
  EXPECT_TRUE(scanout.show(600));
  drm.scheduleHotplug(100000, "/dev/dri/card1", "HDMI-A-1", false);
  drm.scheduleHotplug(200000, "/dev/dri/card1", "HDMI-A-1", true,
                      {fake_drm::mode(1280, 1024, 60, true)});
  bool rebuilt = false;
  while (drm.now_us < 5000000 && !rebuilt) {
    drm.advanceUs(5000);
    try {
      scanout.show(601);
    } catch (const PlatformError& e) {
      rebuilt = true;
      EXPECT_NE(std::string(e.what()).find("came back without a 1920x1080 mode"), std::string::npos)
          << e.what();
    }
  }
  EXPECT_TRUE(rebuilt);
}

}  // namespace
}  // namespace skin
