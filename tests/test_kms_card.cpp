// Card selection, waiting for a display and DRM master, on recorded board layouts through the
// fake DRM (tests/fakes/fake_drm.*). Each layout is what `ls /dev/dri` and modetest show on
// that board at first boot; each test says which card, connector and mode the kiosk takes.
#include <gtest/gtest.h>

#include <set>
#include <string>
#include <vector>

#include "fake_drm.hpp"
#include "platform/kms_card.hpp"

namespace skin {
namespace {

using fake_drm::FakeDrm;

struct Log {
  std::vector<std::string> lines;
  std::function<void(const std::string&)> sink() {
    return [this](const std::string& line) { lines.push_back(line); };
  }
  bool has(const std::string& part) const {
    for (const auto& l : lines) {
      if (l.find(part) != std::string::npos) return true;
    }
    return false;
  }
};

void expectOnlyOpen(const FakeDrm& drm, const KmsCard& card) {
  EXPECT_EQ(drm.open_fds.size(), 1u) << "every card but the chosen one is closed";
  EXPECT_EQ(drm.open_fds.count(card.fd), 1u);
}

TEST(KmsCardTest, RaspberryPi4TakesVc4NotTheRenderOnlyV3d) {
  FakeDrm drm(fake_drm::raspberryPi4());
  Log log;
  const KmsCard card = selectKmsCard(drm, {}, log.sink());
  EXPECT_EQ(card.path, "/dev/dri/card1");
  EXPECT_EQ(card.driver, "vc4");
  EXPECT_EQ(card.output.name, "HDMI-A-1");
  EXPECT_EQ(card.output.mode.width, 1920);
  EXPECT_EQ(card.output.mode.height, 1080);
  EXPECT_EQ(card.output.mode.refresh_hz, 60);
  EXPECT_EQ(card.output.crtc_id, 103u) << "the first CRTC HDMI0's encoder can reach";
  EXPECT_EQ(card.output.crtc_index, 3);
  expectOnlyOpen(drm, card);
  EXPECT_TRUE(log.has("/dev/dri/card0: v3d, render-only"));
  EXPECT_TRUE(log.has("driver vc4"));
}

TEST(KmsCardTest, Imx8mPlusReachesHdmiOnTheThirdLcdif) {
  FakeDrm drm(fake_drm::imx8mPlus());
  Log log;
  const KmsCard card = selectKmsCard(drm, {}, log.sink());
  EXPECT_EQ(card.path, "/dev/dri/card3");
  EXPECT_EQ(card.driver, "imx-lcdif");
  EXPECT_EQ(card.output.name, "HDMI-A-1");
  expectOnlyOpen(drm, card);
  EXPECT_EQ(drm.opened.size(), 4u) << "DSI and LVDS cards without a display were passed over";
  EXPECT_TRUE(log.has("card1: imx-lcdif, no connected connector (connectors: DSI-1 disconnected)"));
}

TEST(KmsCardTest, SimpledrmIsDemotedBelowVc4) {
  FakeDrm drm(fake_drm::simpledrmAndVc4());
  Log log;
  const KmsCard card = selectKmsCard(drm, {}, log.sink());
  EXPECT_EQ(card.driver, "vc4");
  EXPECT_EQ(card.path, "/dev/dri/card1");
  expectOnlyOpen(drm, card);
  EXPECT_TRUE(log.has("simpledrm (firmware framebuffer)"));
}

TEST(KmsCardTest, SimpledrmAloneIsTakenAndSaysSo) {
  FakeDrm drm(fake_drm::simpledrmOnly());
  Log log;
  const KmsCard card = selectKmsCard(drm, {}, log.sink());
  EXPECT_EQ(card.driver, "simpledrm");
  EXPECT_EQ(card.output.name, "Unknown-1");
  expectOnlyOpen(drm, card);
  EXPECT_TRUE(log.has("firmware framebuffer: no GPU driver has taken the display"));
}

TEST(KmsCardTest, NamedConnectorOnTheSecondCard) {
  FakeDrm drm(fake_drm::laptopWithUsbDisplay());
  Log log;
  KmsOutputSpec spec;
  spec.connector = "DVI-I-1";
  const KmsCard card = selectKmsCard(drm, spec, log.sink());
  EXPECT_EQ(card.path, "/dev/dri/card1");
  EXPECT_EQ(card.driver, "udl");
  EXPECT_EQ(card.output.name, "DVI-I-1");
  EXPECT_EQ(card.output.mode.width, 1280);
  expectOnlyOpen(drm, card);
  // Unnamed, the first card with a display wins.
  FakeDrm again(fake_drm::laptopWithUsbDisplay());
  EXPECT_EQ(selectKmsCard(again, {}, log.sink()).output.name, "eDP-1");
}

TEST(KmsCardTest, RequestedSizeAndPreferredMode) {
  FakeDrm drm(fake_drm::raspberryPi4());
  Log log;
  KmsOutputSpec spec;
  spec.width = 1280;
  spec.height = 720;
  const KmsCard card = selectKmsCard(drm, spec, log.sink());
  EXPECT_EQ(card.output.mode.width, 1280);
  drm.close(card.fd);
  spec.width = 3840;
  spec.height = 2160;
  try {
    selectKmsCard(drm, spec, log.sink());
    FAIL() << "no 3840x2160 mode";
  } catch (const KmsModeError& e) {
    EXPECT_NE(std::string(e.what()).find("no such mode (modes: 1920x1080, 1920x1080, 1280x720"),
              std::string::npos)
        << e.what();
  }
  EXPECT_TRUE(drm.open_fds.empty()) << "a throw closes what it opened";
}

TEST(KmsCardTest, NoDisplayNamesEveryCard) {
  std::vector<fake_drm::Card> cards = fake_drm::raspberryPi4();
  cards[1].connectors[0].connected = false;
  FakeDrm drm(cards);
  Log log;
  try {
    selectKmsCard(drm, {}, log.sink());
    FAIL();
  } catch (const KmsUnavailableError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("/dev/dri/card0: v3d, render-only"), std::string::npos) << what;
    EXPECT_NE(what.find("/dev/dri/card1: vc4, no connected connector (connectors: HDMI-A-1 "
                        "disconnected, HDMI-A-2 disconnected, Writeback-1 disconnected)"),
              std::string::npos)
        << what;
  }
  EXPECT_TRUE(drm.open_fds.empty());
}

TEST(KmsCardTest, NoDrmDeviceSaysWhatIsMissing) {
  FakeDrm drm;
  drm.enumerate_errno = ENOENT;
  Log log;
  try {
    selectKmsCard(drm, {}, log.sink());
    FAIL();
  } catch (const KmsUnavailableError& e) {
    EXPECT_NE(std::string(e.what()).find("no DRM device (drmGetDevices2: ENOENT"),
              std::string::npos)
        << e.what();
  }
}

TEST(KmsCardTest, WaitsForATvTurnedOnLateAndLogsOnce) {
  std::vector<fake_drm::Card> cards = fake_drm::raspberryPi4();
  cards[1].connectors[0].connected = false;
  cards[1].connectors[0].modes.clear();
  FakeDrm drm(cards);
  drm.scheduleHotplug(3500000, "/dev/dri/card1", "HDMI-A-1", true);
  Log card_log, wait_log;
  int ticks = 0;
  KmsOutputSpec spec;
  spec.display_timeout_s = 0;  // the unit's: forever
  const KmsCard card =
      waitForKmsCard(drm, spec, card_log.sink(), wait_log.sink(), [&] { ++ticks; });
  EXPECT_EQ(card.output.name, "HDMI-A-1");
  EXPECT_EQ(drm.now_us, 4000000) << "without udev: re-probed on the second after the TV came on";
  EXPECT_EQ(ticks, 4);
  ASSERT_EQ(wait_log.lines.size(), 1u);
  EXPECT_NE(wait_log.lines[0].find("waiting for a display"), std::string::npos);
  EXPECT_NE(wait_log.lines[0].find("re-probing every second, no time limit"), std::string::npos);
  EXPECT_EQ(card_log.lines.size(), 2u) << "per-card lines of the first pass only";
  expectOnlyOpen(drm, card);
}

TEST(KmsCardTest, UdevEventWakesTheWaitAtOnce) {
  FakeDrm drm;  // no card yet: vc4 probes late
  drm.udev = true;
  drm.scheduleCardAppears(2300000, fake_drm::raspberryPi4()[1]);
  Log card_log, wait_log;
  KmsOutputSpec spec;
  spec.display_timeout_s = 0;
  const KmsCard card = waitForKmsCard(drm, spec, card_log.sink(), wait_log.sink(), nullptr);
  EXPECT_EQ(card.driver, "vc4");
  EXPECT_EQ(drm.now_us, 2300000);
  ASSERT_EQ(wait_log.lines.size(), 1u);
  EXPECT_NE(wait_log.lines[0].find("udev hotplug events"), std::string::npos);
}

TEST(KmsCardTest, DisplayTimeoutGivesUpNamingWhatIsMissing) {
  FakeDrm drm;
  drm.enumerate_errno = ENOENT;
  Log card_log, wait_log;
  KmsOutputSpec spec;
  spec.display_timeout_s = 2;
  try {
    waitForKmsCard(drm, spec, card_log.sink(), wait_log.sink(), nullptr);
    FAIL();
  } catch (const KmsUnavailableError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("no DRM device"), std::string::npos) << what;
    EXPECT_NE(what.find("gave up after --display-timeout 2 s"), std::string::npos) << what;
  }
  EXPECT_EQ(drm.now_us, 2000000);
}

TEST(KmsCardTest, NoSuchModeDoesNotWait) {
  FakeDrm drm(fake_drm::raspberryPi4());
  Log log;
  KmsOutputSpec spec;
  spec.width = 640;
  spec.height = 400;
  spec.display_timeout_s = 0;
  EXPECT_THROW(waitForKmsCard(drm, spec, log.sink(), log.sink(), nullptr), KmsModeError);
  EXPECT_EQ(drm.now_us, 0);
}

TEST(KmsCardTest, MasterHeldByADisplayManagerIsADistinctError) {
  std::vector<fake_drm::Card> cards = fake_drm::raspberryPi4();
  cards[1].master_on_open = false;
  FakeDrm drm(cards);
  drm.processes = {"systemd", "lightdm", "Xorg"};
  Log log;
  KmsCard card = selectKmsCard(drm, {}, log.sink());
  try {
    acquireDrmMaster(drm, &card);
    FAIL();
  } catch (const KmsMasterError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("another process holds DRM master (drmSetMaster: EBUSY"), std::string::npos)
        << what;
    EXPECT_NE(what.find("likely holder: lightdm (a display manager)"), std::string::npos) << what;
  }
  EXPECT_EQ(drm.set_master_calls, 6);
  EXPECT_EQ(drm.slept_us, (250 + 500 + 1000 + 2000 + 4000) * 1000) << "back-off doubles";
  EXPECT_NE(kKmsMasterBusyExitCode, 2);
}

TEST(KmsCardTest, MasterReleasedDuringTheBackOffIsTaken) {
  std::vector<fake_drm::Card> cards = fake_drm::raspberryPi4();
  cards[1].master_on_open = false;
  cards[1].master_free_at_us = 600000;  // Plymouth quits
  FakeDrm drm(cards);
  Log log;
  KmsCard card = selectKmsCard(drm, {}, log.sink());
  EXPECT_NO_THROW(acquireDrmMaster(drm, &card));
  EXPECT_EQ(drm.set_master_calls, 3) << "tries at 0, 0.25 and 0.75 s";
}

TEST(KmsCardTest, MasterOnOpenNeedsNoSetMaster) {
  FakeDrm drm(fake_drm::raspberryPi4());
  Log log;
  KmsCard card = selectKmsCard(drm, {}, log.sink());
  acquireDrmMaster(drm, &card);
  EXPECT_EQ(drm.set_master_calls, 0);
}

// The packaged unit runs as skin-es, without CAP_SYS_ADMIN: the card opened while Plymouth
// held master can never be made master; once Plymouth quits, a fresh open is master.
TEST(KmsCardTest, UnprivilegedKioskReopensTheCardOnceTheSplashHasGone) {
  std::vector<fake_drm::Card> cards = fake_drm::raspberryPi4();
  cards[1].master_on_open = false;
  cards[1].unprivileged = true;
  cards[1].master_free_at_us = 600000;  // Plymouth quits
  FakeDrm drm(cards);
  Log log;
  KmsCard card = selectKmsCard(drm, {}, log.sink());
  const int first_fd = card.fd;
  EXPECT_NO_THROW(acquireDrmMaster(drm, &card));
  EXPECT_NE(card.fd, first_fd) << "the card was opened afresh";
  EXPECT_TRUE(drm.isMaster(card.fd));
  EXPECT_EQ(drm.open_fds, (std::set<int>{card.fd})) << "the old fd is closed, no other is open";
  EXPECT_EQ(drm.set_master_calls, 3) << "tries at 0, 0.25 and 0.75 s";
}

TEST(KmsCardTest, UnprivilegedKioskWhoseHolderStaysFailsWithoutLeakingFds) {
  std::vector<fake_drm::Card> cards = fake_drm::raspberryPi4();
  cards[1].master_on_open = false;
  cards[1].unprivileged = true;
  FakeDrm drm(cards);
  drm.processes = {"systemd", "plymouthd"};
  Log log;
  KmsCard card = selectKmsCard(drm, {}, log.sink());
  const int first_fd = card.fd;
  try {
    acquireDrmMaster(drm, &card);
    FAIL();
  } catch (const KmsMasterError& e) {
    EXPECT_NE(std::string(e.what()).find("(drmSetMaster: EACCES"), std::string::npos) << e.what();
  }
  EXPECT_EQ(card.fd, first_fd);
  EXPECT_EQ(drm.open_fds, (std::set<int>{first_fd}))
      << "each fresh open that was not master is closed";
}

}  // namespace
}  // namespace skin
