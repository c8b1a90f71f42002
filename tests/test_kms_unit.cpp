// The systemd unit this tree installs (board_configs/skinrender-kiosk.service.in, configured by
// cmake/packaging.cmake into the build tree) and the sd_notify protocol the kiosk speaks to it
// (platform/systemd_notify.*).
#include <gtest/gtest.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "platform/systemd_notify.hpp"

namespace skin {
namespace {

const std::string kUnitPath = SKIN_KIOSK_UNIT;

std::string readUnit() {
  std::ifstream in(kUnitPath);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// The unit's directive lines ("Key=value"), comments left out.
std::string directives() {
  std::istringstream in(readUnit());
  std::string line, out;
  while (std::getline(in, line)) {
    if (!line.empty() && line[0] != '#') out += line + "\n";
  }
  return out;
}

TEST(KmsUnitTest, SystemdAnalyzeVerifyIsClean) {
  const std::string analyze = SYSTEMD_ANALYZE;
  ASSERT_FALSE(analyze.empty() || analyze.find("NOTFOUND") != std::string::npos)
      << "systemd-analyze is missing: scripts/install_deps.sh installs systemd";
  // verify checks that ExecStart exists: point the installed path at the binary this tree built.
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("skin_unit_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  std::string unit = readUnit();
  const std::string installed = SKIN_INSTALL_FULL_BINDIR "/skinrender";
  const std::size_t at = unit.find("ExecStart=" + installed);
  ASSERT_NE(at, std::string::npos);
  unit.replace(at + 10, installed.size(), SKINRENDER_EXE);
  const std::filesystem::path copy = dir / "skinrender-kiosk.service";
  std::ofstream(copy) << unit;
  const std::string command = analyze + " verify " + copy.string() + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  std::string output;
  std::array<char, 4096> buffer{};
  while (fgets(buffer.data(), buffer.size(), pipe)) output += buffer.data();
  const int status = pclose(pipe);
  std::filesystem::remove_all(dir);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << output;
  EXPECT_EQ(output, "") << "verify warns (unknown keys are only warnings)";
}

TEST(KmsUnitTest, StartsAfterTheSplashOwnsTty1AndNeverGivesUp) {
  const std::string unit = directives();
  EXPECT_NE(unit.find("After=plymouth-quit-wait.service systemd-user-sessions.service"),
            std::string::npos);
  EXPECT_NE(unit.find("Conflicts=getty@tty1.service display-manager.service"), std::string::npos);
  EXPECT_EQ(unit.find("udev-settle"), std::string::npos);
  EXPECT_NE(unit.find("StartLimitIntervalSec=0\n"), std::string::npos);
  EXPECT_NE(unit.find("Restart=always\n"), std::string::npos);
  EXPECT_NE(unit.find("Type=notify\n"), std::string::npos);
  EXPECT_NE(unit.find("WatchdogSec="), std::string::npos);
  EXPECT_NE(unit.find("--display-timeout 0"), std::string::npos) << "the unit waits forever";
  EXPECT_EQ(unit.find("MESA_LOADER_DRIVER_OVERRIDE"), std::string::npos);
}

TEST(KmsUnitTest, OnlyGroupsEveryBoardHas) {
  const std::string unit = directives();
  const std::size_t at = unit.find("SupplementaryGroups=");
  ASSERT_NE(at, std::string::npos);
  const std::string groups = unit.substr(at, unit.find('\n', at) - at);
  EXPECT_EQ(groups, "SupplementaryGroups=video render") << "a missing group fails with 216/GROUP";
}

TEST(KmsUnitTest, ExecStartIsTheBinaryOfTheInstallPrefix) {
  const std::string unit = directives();
  EXPECT_NE(unit.find("\nExecStart=" SKIN_INSTALL_FULL_BINDIR "/skinrender kiosk "),
            std::string::npos)
      << unit;
  const std::string text = readUnit();
  EXPECT_EQ(text.find("@CMAKE_"), std::string::npos) << "a placeholder configure_file left";
  EXPECT_EQ(text.find("@SKIN_"), std::string::npos) << "a placeholder configure_file left";
  EXPECT_NE(text.find("/skin-es/boards"), std::string::npos) << "the comment names the folder";
}

// Its own user, and the sandbox a KMS kiosk allows: /dev/dri, /dev/gpiochip* and the vendor GPU
// nodes stay reachable, everything it writes is under its RuntimeDirectory, except the shader
// caches, which must outlive a reboot (CacheDirectory, where skinrender and Mesa keep them).
TEST(KmsUnitTest, RunsAsItsOwnUserInASandboxThatKeepsTheDevices) {
  const std::string unit = directives();
  for (const char* line :
       {"User=skin-es\n", "Group=skin-es\n", "NoNewPrivileges=yes\n", "ProtectSystem=strict\n",
        "ProtectHome=yes\n", "PrivateTmp=yes\n", "RuntimeDirectory=skinrender\n",
        "CacheDirectory=skinrender\n", "Environment=MESA_SHADER_CACHE_DIR=%C/skinrender\n",
        "CapabilityBoundingSet=\n"}) {
    EXPECT_NE(unit.find(std::string("\n") + line), std::string::npos) << line;
  }
  // A /dev without the GPU (PrivateDevices), or a device allow-list (DeviceAllow, ProtectClock
  // implies one), shuts the kiosk out of its display; llvmpipe's JIT needs W+X pages.
  for (const char* key : {"PrivateDevices=", "DeviceAllow=", "DevicePolicy=", "ProtectClock=",
                          "MemoryDenyWriteExecute=", "PrivateUsers=", "PrivateNetwork="}) {
    EXPECT_EQ(unit.find(std::string("\n") + key), std::string::npos) << key;
  }
  // ProtectSystem=strict leaves only the RuntimeDirectory writable: the stats go there.
  EXPECT_NE(unit.find("--stats-json /run/skinrender/"), std::string::npos);
  EXPECT_EQ(unit.find("--dump-every"), std::string::npos) << "a dump folder needs a StateDirectory";
}

// A datagram socket standing in for systemd's notify socket.
struct NotifySocket {
  NotifySocket() {
    fd = socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    path = (std::filesystem::temp_directory_path() / ("skin_notify_" + std::to_string(getpid())))
               .string();
    sockaddr_un address{};
    address.sun_family = AF_UNIX;
    std::strncpy(address.sun_path, path.c_str(), sizeof address.sun_path - 1);
    unlink(path.c_str());
    bound = bind(fd, reinterpret_cast<sockaddr*>(&address), sizeof address) == 0;
    setenv("NOTIFY_SOCKET", path.c_str(), 1);
  }
  ~NotifySocket() {
    unsetenv("NOTIFY_SOCKET");
    unsetenv("WATCHDOG_USEC");
    unsetenv("WATCHDOG_PID");
    close(fd);
    unlink(path.c_str());
  }
  std::string receive() {
    char message[512];
    const ssize_t n = recv(fd, message, sizeof message, MSG_DONTWAIT);
    return n > 0 ? std::string(message, static_cast<std::size_t>(n)) : "";
  }
  int fd;
  std::string path;
  bool bound;
};

TEST(SystemdNotifyTest, ReadyAndStatusReachTheSocket) {
  NotifySocket socket;
  ASSERT_TRUE(socket.bound);
  EXPECT_TRUE(systemdNotifyReady("presenting on HDMI-A-1"));
  EXPECT_EQ(socket.receive(), "READY=1\nSTATUS=presenting on HDMI-A-1");
  EXPECT_TRUE(systemdNotifyStatus("waiting for a display"));
  EXPECT_EQ(socket.receive(), "STATUS=waiting for a display");
}

TEST(SystemdNotifyTest, WatchdogOnlyWhenAskedAndRateLimited) {
  NotifySocket socket;
  ASSERT_TRUE(socket.bound);
  EXPECT_FALSE(systemdNotifyWatchdog()) << "no WATCHDOG_USEC: no watchdog";
  setenv("WATCHDOG_USEC", "30000000", 1);
  setenv("WATCHDOG_PID", "1", 1);  // meant for another process
  EXPECT_EQ(systemdWatchdogUs(), 0);
  setenv("WATCHDOG_PID", std::to_string(getpid()).c_str(), 1);
  EXPECT_EQ(systemdWatchdogUs(), 30000000);
  EXPECT_TRUE(systemdNotifyWatchdog());
  EXPECT_EQ(socket.receive(), "WATCHDOG=1");
  EXPECT_FALSE(systemdNotifyWatchdog()) << "every frame may call it: one per WatchdogSec/4";
  EXPECT_EQ(socket.receive(), "");
}

TEST(SystemdNotifyTest, NothingOutsideANotifyUnit) {
  unsetenv("NOTIFY_SOCKET");
  EXPECT_FALSE(systemdNotifyReady("x"));
}

}  // namespace
}  // namespace skin
