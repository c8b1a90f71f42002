// Board config files: every shipped file validates, each kind of bad input gets its one-line
// message, presets map into RenderSettings and are lowered to what the live GPU allows.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <future>
#include <sstream>

#include <nlohmann/json.hpp>

#include "config/board_catalog.hpp"
#include "config/board_config.hpp"

namespace skin {
namespace {

using Json = nlohmann::ordered_json;

// The embedded generic-mesa file as a JSON value a test can break in one place.
Json genericMesa() {
  for (const EmbeddedBoardConfig& b : embeddedBoardConfigs()) {
    if (std::string(b.name) == "generic-mesa") return Json::parse(b.json);
  }
  ADD_FAILURE() << "generic-mesa is not embedded";
  return Json::object();
}

Json withSwitch() {
  Json j = genericMesa();
  j["quality_switch"] = {{"chip", "gpiochip0"}, {"lines", {17, 27}},
                         {"active_low", true},  {"bias", "pull-up"},
                         {"debounce_ms", 25},   {"positions", {"low", "medium", "high", "high"}}};
  return j;
}

std::string errorOf(const Json& j, const std::string& source = "board_configs/rpi4.json") {
  try {
    parseBoardConfig(j.dump(2), source);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

std::string errorOfText(const std::string& text) {
  try {
    parseBoardConfig(text, "bad.json");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

// A GPU's limits without multisampling: GL_MAX_SAMPLES unknown, so msaa_samples is not fitted.
GpuLimits limitsOf(int max_texture_size, bool float_render_targets, const std::string& renderer) {
  GpuLimits limits;
  limits.max_texture_size = max_texture_size;
  limits.float_render_targets = float_render_targets;
  limits.renderer = renderer;
  return limits;
}

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(ShippedBoards, AllSixAreEmbeddedAndValidate) {
  const std::vector<std::string> expected = {"generic-mesa", "imx8mp", "jetson-orin-nano",
                                             "rk3588",       "rpi4",   "rpi5"};
  EXPECT_EQ(shippedBoardNames(), expected);
  const std::vector<BoardConfig> boards = shippedBoards();
  ASSERT_EQ(boards.size(), expected.size());
  for (const BoardConfig& b : boards) {
    SCOPED_TRACE(b.source);
    EXPECT_NO_THROW(b.preset("low"));
    EXPECT_NO_THROW(b.preset("medium"));
    EXPECT_NO_THROW(b.preset(b.default_preset));
    EXPECT_FALSE(b.provenance.sources.empty()) << "every file says where its values came from";
    for (const QualityPreset& p : b.presets) EXPECT_LE(p.light_map_size, b.max_light_map_size);
  }
}

TEST(ShippedBoards, FilesOnDiskValidateAndMatchTheEmbeddedCopies) {
  const std::vector<std::string> files = listBoardFiles(SKIN_SOURCE_DIR "/board_configs");
  ASSERT_EQ(files.size(), embeddedBoardConfigs().size());
  for (size_t i = 0; i < files.size(); ++i) {
    SCOPED_TRACE(files[i]);
    const BoardConfig b = loadBoardConfig(files[i]);
    EXPECT_EQ(b.name, embeddedBoardConfigs()[i].name) << "the name matches the file name";
    EXPECT_EQ(readFile(files[i]), embeddedBoardConfigs()[i].json);
  }
}

TEST(ShippedBoards, OnlyGenericMesaClaimsHardwareVerifiedValues) {
  for (const BoardConfig& b : shippedBoards()) {
    if (b.name == "generic-mesa") {
      EXPECT_FALSE(b.provenance.verified.empty());
    } else {
      EXPECT_TRUE(b.provenance.verified.empty()) << b.name;
      EXPECT_FALSE(b.provenance.datasheet.empty()) << b.name;
    }
  }
}

TEST(ShippedBoards, PresetsKeepFileOrder) {
  const BoardConfig b = resolveBoardConfig("rk3588");
  EXPECT_EQ(b.presetNames(), (std::vector<std::string>{"low", "medium", "high", "ultra"}));
  EXPECT_EQ(b.quality_switch.lines.size(), 2u);
}

TEST(ResolveBoard, ANameFindsTheEmbeddedCopyFromAnyFolder) {
  const BoardConfig b = resolveBoardConfig("generic-mesa");
  EXPECT_EQ(b.name, "generic-mesa");
  EXPECT_EQ(b.source, "board_configs/generic-mesa.json (built in)");
}

TEST(ResolveBoard, APathReadsTheFile) {
  const BoardConfig b = resolveBoardConfig(SKIN_SOURCE_DIR "/board_configs/rpi4.json");
  EXPECT_EQ(b.name, "rpi4");
  EXPECT_EQ(b.source, SKIN_SOURCE_DIR "/board_configs/rpi4.json");
}

TEST(ResolveBoard, UnknownNameListsTheShippedBoards) {
  try {
    resolveBoardConfig("rpi3");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(),
                 "--board rpi3: no shipped board of that name (shipped: generic-mesa, imx8mp, "
                 "jetson-orin-nano, rk3588, rpi4, rpi5; or give a path to a .json file)");
  }
}

TEST(ResolveBoard, MissingFileNamesIt) {
  try {
    resolveBoardConfig("no/such.json");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "no/such.json: cannot open board config: No such file or directory");
  }
}

TEST(ListBoardFiles, UnreadableFolderIsAConfigError) {
  EXPECT_THROW(listBoardFiles("/no/such/folder"), ConfigError);
}

// --- Files that are not board files: refused by kind, before anything is read. --------------
// A kiosk re-reads its board file on SIGHUP, so whatever the path names (a FIFO, /dev/zero, a
// file that never ends, 200,000 '[') must cost one line and no time or memory to speak of.

class BoardFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("skin-board-file-" + std::to_string(::getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  void write(const std::string& name, const std::string& text) const {
    std::ofstream(path(name), std::ios::binary) << text;
  }

  // loadBoardConfig() on another thread, given `timeout` to answer: a reader that blocks fails
  // the test instead of hanging it.
  static std::string loadError(const std::string& file,
                               std::chrono::milliseconds timeout = std::chrono::seconds(10)) {
    auto answer = std::async(std::launch::async, [file]() -> std::string {
      try {
        loadBoardConfig(file);
      } catch (const ConfigError& e) {
        return e.what();
      }
      return "(no error)";
    });
    if (answer.wait_for(timeout) != std::future_status::ready) {
      // A FIFO's blocked reader is released by a writer that comes and goes.
      const int writer = ::open(file.c_str(), O_WRONLY | O_NONBLOCK);
      if (writer >= 0) ::close(writer);
      answer.wait();
      return "(blocked for longer than the timeout)";
    }
    return answer.get();
  }

  std::filesystem::path dir_;
};

TEST_F(BoardFile, FifoIsRefusedWithoutWaitingForAWriter) {
  ASSERT_EQ(::mkfifo(path("board.json").c_str(), 0600), 0) << std::strerror(errno);
  const auto start = std::chrono::steady_clock::now();
  EXPECT_EQ(loadError(path("board.json")),
            path("board.json") + ": cannot read board config: a FIFO, not a regular file");
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(1));
}

TEST_F(BoardFile, SymlinkToDevZeroIsRefusedAsTheDeviceItNames) {
  std::filesystem::create_symlink("/dev/zero", path("board.json"));
  EXPECT_EQ(loadError(path("board.json")),
            path("board.json") +
                ": cannot read board config: resolves to /dev/zero, a character device, not a "
                "regular file");
}

TEST_F(BoardFile, DirectoryIsRefused) {
  std::filesystem::create_directories(path("board.json"));
  EXPECT_EQ(loadError(path("board.json")),
            path("board.json") + ": cannot read board config: a directory, not a regular file");
}

TEST_F(BoardFile, SocketIsRefusedByKind) {
  const int server = ::socket(AF_UNIX, SOCK_STREAM, 0);
  ASSERT_GE(server, 0) << std::strerror(errno);
  sockaddr_un address{};
  address.sun_family = AF_UNIX;
  const std::string socket_path = path("board.json");
  ASSERT_LT(socket_path.size(), sizeof address.sun_path);
  std::strcpy(address.sun_path, socket_path.c_str());
  ASSERT_EQ(::bind(server, reinterpret_cast<const sockaddr*>(&address), sizeof address), 0)
      << std::strerror(errno);
  ASSERT_EQ(::listen(server, 1), 0);
  EXPECT_EQ(loadError(socket_path),
            socket_path + ": cannot read board config: a socket, not a regular file");
  ::close(server);
}

// A block device node is made where the test may (root with CAP_MKNOD); it is only stat()ed.
TEST_F(BoardFile, BlockDeviceIsRefusedByKind) {
  if (::mknod(path("board.json").c_str(), S_IFBLK | 0600, makedev(7, 0)) != 0) {
    GTEST_SKIP() << "cannot make a block device node here (" << std::strerror(errno) << ")";
  }
  EXPECT_EQ(loadError(path("board.json")),
            path("board.json") + ": cannot read board config: a block device, not a regular file");
}

TEST_F(BoardFile, RelativeSymlinkToARegularFileIsFollowed) {
  write("real.json", genericMesa().dump(2));
  std::filesystem::create_symlink("real.json", path("board.json"));
  const BoardConfig b = loadBoardConfig(path("board.json"));
  EXPECT_EQ(b.name, "generic-mesa");
  EXPECT_EQ(b.source, path("board.json"));
}

// The cap is exact: a board padded to 1 MiB with spaces loads, one byte more is refused before a
// byte is read.
TEST_F(BoardFile, SizeCapIsOneMebibyteExactly) {
  const std::string board = genericMesa().dump(2);
  ASSERT_EQ(kMaxBoardFileBytes, 1048576u);
  write("full.json", board + std::string(kMaxBoardFileBytes - board.size(), ' '));
  EXPECT_EQ(loadBoardConfig(path("full.json")).name, "generic-mesa");
  write("over.json", board + std::string(kMaxBoardFileBytes - board.size() + 1, ' '));
  EXPECT_EQ(loadError(path("over.json")),
            path("over.json") +
                ": cannot read board config: 1048577 bytes, over the 1 MiB limit for a board "
                "file");
}

// A regular file whose size says 0 and whose reads never end: /proc/self/pagemap gives 8 bytes
// for every page of the address space. The cap holds while reading, not only at fstat().
TEST_F(BoardFile, FileThatGrowsWhileReadIsCutAtTheCap) {
  const std::string file = "/proc/self/pagemap";
  struct stat info {};
  if (::stat(file.c_str(), &info) != 0 || info.st_size != 0 || ::access(file.c_str(), R_OK) != 0) {
    GTEST_SKIP() << file << " is not a readable regular file of size 0 here";
  }
  EXPECT_EQ(loadError(file), file +
                                 ": cannot read board config: grew past the 1 MiB limit for a "
                                 "board file while being read");
}

// Nesting is refused as the 33rd level opens: 32 levels parse (and then fail the schema).
TEST_F(BoardFile, NestingCapIsThirtyTwoLevels) {
  ASSERT_EQ(kMaxBoardJsonDepth, 32);
  auto nested = [](int arrays) {
    return "{\"name\": " + std::string(arrays, '[') + std::string(arrays, ']') + "}";
  };
  EXPECT_EQ(errorOfText(nested(31)).rfind("bad.json: name: expected a string, got an array [[[", 0),
            0u);
  EXPECT_EQ(errorOfText(nested(32)),
            "bad.json: JSON nests arrays and objects deeper than 32 levels (the limit for this "
            "file)");
}

TEST_F(BoardFile, TwoHundredThousandOpenBracketsAreRefusedAtOnce) {
  write("board.json", std::string(200000, '['));
  const auto start = std::chrono::steady_clock::now();
  EXPECT_EQ(loadError(path("board.json")),
            path("board.json") +
                ": JSON nests arrays and objects deeper than 32 levels (the limit for this "
                "file)");
  // Before the cap this took 30 s and 7.6 GB (the paths of n levels hold n² characters).
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(1));
}

// --- One test per kind of bad input, each checking the whole one-line message. ---------------

TEST(BadConfig, OutOfRange) {
  Json j = genericMesa();
  j["presets"]["high"]["blur_passes"] = 40;
  EXPECT_EQ(errorOf(j),
            "board_configs/rpi4.json: presets.high.blur_passes: 40 is out of range [0, 16]");
}

TEST(BadConfig, OutOfRangeFraction) {
  Json j = genericMesa();
  j["presets"]["low"]["lod"]["hysteresis"] = 0.9;
  EXPECT_EQ(errorOf(j),
            "board_configs/rpi4.json: presets.low.lod.hysteresis: 0.9 is out of range [0, 0.5]");
}

TEST(BadConfig, UnknownKey) {
  Json j = genericMesa();
  j["presets"]["high"]["blurpasses"] = 4;
  EXPECT_EQ(errorOf(j),
            "board_configs/rpi4.json: presets.high.blurpasses: unknown key (allowed here: "
            "light_map_size, blur_passes, poisson_taps, shadow_map_size, hair_shadows, dilation, "
            "lod)");
}

TEST(BadConfig, UnknownTopLevelKey) {
  Json j = genericMesa();
  j["gpu"] = "v3d";
  EXPECT_EQ(errorOf(j).rfind("board_configs/rpi4.json: gpu: unknown key (allowed here: name, ", 0),
            0u);
}

TEST(BadConfig, WrongType) {
  Json j = genericMesa();
  j["presets"]["high"]["blur_passes"] = "4";
  EXPECT_EQ(errorOf(j),
            "board_configs/rpi4.json: presets.high.blur_passes: expected an integer in [0, 16], "
            "got a string \"4\"");
}

TEST(BadConfig, FractionWhereAnIntegerBelongs) {
  Json j = genericMesa();
  j["target_fps"] = 29.97;
  EXPECT_EQ(errorOf(j),
            "board_configs/rpi4.json: target_fps: expected an integer in [1, 240], got a "
            "fractional number 29.97");
}

TEST(BadConfig, WrongTypeBoolean) {
  Json j = genericMesa();
  j["presets"]["low"]["dilation"] = 0;
  EXPECT_EQ(errorOf(j),
            "board_configs/rpi4.json: presets.low.dilation: expected true or false, got a "
            "number 0");
}

TEST(BadConfig, MissingRequiredKey) {
  Json j = genericMesa();
  j["presets"]["high"].erase("shadow_map_size");
  EXPECT_EQ(errorOf(j),
            "board_configs/rpi4.json: presets.high.shadow_map_size: missing required key (a "
            "power of two in [64, 8192])");
}

TEST(BadConfig, MissingProvenance) {
  Json j = genericMesa();
  j.erase("provenance");
  EXPECT_EQ(errorOf(j),
            "board_configs/rpi4.json: provenance: missing required key (an object: which values "
            "were verified on hardware, which are from datasheets)");
}

TEST(BadConfig, MissingRequiredPreset) {
  Json j = genericMesa();
  j["presets"].erase("high");
  EXPECT_EQ(errorOf(j),
            "board_configs/rpi4.json: presets.high: missing required preset (every board has "
            "low, medium and high)");
}

TEST(BadConfig, DefaultPresetNamesNoPreset) {
  Json j = genericMesa();
  j["default_preset"] = "ultra";
  EXPECT_EQ(errorOf(j),
            "board_configs/rpi4.json: default_preset: \"ultra\" names no preset (presets: low, "
            "medium, high)");
}

TEST(BadConfig, SwitchPositionNamesNoPreset) {
  Json j = withSwitch();
  j["quality_switch"]["positions"][3] = "ultra";
  EXPECT_EQ(errorOf(j),
            "board_configs/rpi4.json: quality_switch.positions[3]: \"ultra\" names no preset "
            "(presets: low, medium, high)");
}

TEST(BadConfig, SwitchNeedsOnePresetPerPosition) {
  Json j = withSwitch();
  j["quality_switch"]["positions"] = {"low", "high"};
  EXPECT_EQ(errorOf(j),
            "board_configs/rpi4.json: quality_switch.positions: 2 entries for 2 line(s); need "
            "exactly 4, one preset per switch position");
}

TEST(BadConfig, SwitchHasAtMostTwoLines) {
  Json j = withSwitch();
  j["quality_switch"]["lines"] = {1, 2, 3};
  EXPECT_EQ(errorOf(j),
            "board_configs/rpi4.json: quality_switch.lines: expected an array of 1 or 2 line "
            "offsets or names, got 3 entries");
}

TEST(BadConfig, SwitchLineByOffsetNeedsAChip) {
  Json j = withSwitch();
  j["quality_switch"].erase("chip");
  EXPECT_EQ(errorOf(j),
            "board_configs/rpi4.json: quality_switch.chip: missing required key (a chip name, "
            "path or label: line 17 is given by offset)");
}

TEST(BadConfig, SwitchLineOfWrongType) {
  Json j = withSwitch();
  j["quality_switch"]["lines"][1] = true;
  EXPECT_EQ(errorOf(j),
            "board_configs/rpi4.json: quality_switch.lines[1]: expected a line offset (integer "
            "in [0, 65535]) or a line name (string), got a boolean true");
}

TEST(BadConfig, SwitchBiasNotInTheList) {
  Json j = withSwitch();
  j["quality_switch"]["bias"] = "pullup";
  EXPECT_EQ(errorOf(j),
            "board_configs/rpi4.json: quality_switch.bias: \"pullup\" is not one of as-is, "
            "disabled, pull-up, pull-down");
}

TEST(BadConfig, EnumValueNotInTheList) {
  Json j = genericMesa();
  j["egl_platform"] = "wayland";
  EXPECT_EQ(errorOf(j),
            "board_configs/rpi4.json: egl_platform: \"wayland\" is not one of auto, egl, osmesa");
}

TEST(BadConfig, MapSizeNotAPowerOfTwo) {
  Json j = genericMesa();
  j["presets"]["medium"]["light_map_size"] = 1000;
  EXPECT_EQ(errorOf(j),
            "board_configs/rpi4.json: presets.medium.light_map_size: 1000 is not a power of two "
            "in [64, 8192]");
}

TEST(BadConfig, LightMapLargerThanTheBoardAllows) {
  Json j = genericMesa();
  j["max_light_map_size"] = 512;
  // The first preset in file order that breaks the limit is named.
  EXPECT_EQ(errorOf(j),
            "board_configs/rpi4.json: presets.medium.light_map_size: 1024 exceeds "
            "max_light_map_size 512");
}

TEST(BadConfig, FarLodCloserThanMediumLod) {
  Json j = genericMesa();
  j["presets"]["high"]["lod"]["far_distance_m"] = 1.0;
  EXPECT_EQ(errorOf(j),
            "board_configs/rpi4.json: presets.high.lod.far_distance_m: 1.0 is out of range [2, "
            "1000]");
}

TEST(BadConfig, CheaperLodLevelMustBeCheaper) {
  Json j = genericMesa();
  j["presets"]["high"]["lod"]["medium_blur_passes"] = 5;
  EXPECT_EQ(errorOf(j),
            "board_configs/rpi4.json: presets.high.lod.medium_blur_passes: 5 is out of range [0, "
            "3]");
}

TEST(BadConfig, ProvenanceNamesNoKey) {
  Json j = genericMesa();
  j["provenance"]["datasheet"] = {"presets.*.blur_pases"};
  EXPECT_EQ(errorOf(j),
            "board_configs/rpi4.json: provenance.datasheet[0]: \"presets.*.blur_pases\" names no "
            "key in this file");
}

TEST(BadConfig, DuplicateKey) {
  EXPECT_EQ(errorOfText(R"({"name": "a", "output": {"width": 8, "width": 9}})"),
            "bad.json: output.width: key appears twice in one object");
}

TEST(BadConfig, InvalidJsonNamesLineAndColumn) {
  EXPECT_EQ(errorOfText("{\n  \"name\": \"a\",\n}"),
            "bad.json: invalid JSON: parse error at line 3, column 1: syntax error while parsing "
            "object key - unexpected '}'; expected string literal");
}

TEST(BadConfig, TopLevelMustBeAnObject) {
  EXPECT_EQ(errorOfText("[1, 2]"), "bad.json: expected an object, got an array");
}

TEST(BadConfig, BadBoardName) {
  Json j = genericMesa();
  j["name"] = "Generic Mesa";
  EXPECT_EQ(errorOf(j),
            "board_configs/rpi4.json: name: \"Generic Mesa\" is not a board name (lower-case "
            "letters, digits, - _)");
}

TEST(BadConfig, MessagesAreOneLine) {
  Json j = genericMesa();
  j["presets"]["high"]["blurpasses"] = 4;
  EXPECT_EQ(errorOf(j).find('\n'), std::string::npos);
}

// --- Switch wiring as parsed. -----------------------------------------------------------------

TEST(SwitchWiring, DefaultsAndLineNames) {
  Json j = genericMesa();
  j["quality_switch"] = {{"lines", {"QUALITY_SW"}}, {"positions", {"medium", "low"}}};
  const BoardConfig b = parseBoardConfig(j.dump(), "t.json");
  EXPECT_TRUE(b.quality_switch.enabled);
  EXPECT_TRUE(b.quality_switch.chip.empty());
  ASSERT_EQ(b.quality_switch.lines.size(), 1u);
  EXPECT_TRUE(b.quality_switch.lines[0].by_name);
  EXPECT_EQ(b.quality_switch.lines[0].name, "QUALITY_SW");
  EXPECT_FALSE(b.quality_switch.active_low);
  EXPECT_EQ(b.quality_switch.bias, GpioBias::kAsIs);
  EXPECT_EQ(b.quality_switch.debounce_ms, 20);
}

TEST(SwitchWiring, GenericMesaShipsWithTheSwitchDisabled) {
  EXPECT_FALSE(resolveBoardConfig("generic-mesa").quality_switch.enabled);
}

// --- Presets into RenderSettings. ------------------------------------------------------------

TEST(ApplyPreset, EveryPresetValueReachesRenderSettings) {
  const BoardConfig b = resolveBoardConfig("rpi4");
  const QualityPreset& p = b.preset("low");
  RenderSettings s;
  applyBoard(b, &s);
  applyPreset(p, &s);
  EXPECT_EQ(s.width, 800);
  EXPECT_EQ(s.height, 480);
  EXPECT_EQ(s.light_map_format, LightMapFormatPreference::kAuto);
  EXPECT_EQ(s.light_map_size, 256);
  EXPECT_EQ(s.blur_passes, 1);
  EXPECT_EQ(s.poisson_taps, 8);
  EXPECT_EQ(s.shadow_map_size, 512);
  EXPECT_FALSE(s.hair_shadows);
  EXPECT_FALSE(s.dilation);
  EXPECT_FLOAT_EQ(s.lod_medium_distance_m, 1.2f);
  EXPECT_FLOAT_EQ(s.lod_far_distance_m, 3.0f);
  EXPECT_EQ(s.lod_medium_blur_passes, 0);
  EXPECT_FLOAT_EQ(s.lod_hysteresis, 0.1f);
}

// --- Lowering to the live GPU. ---------------------------------------------------------------

TEST(FitToLimits, PresetThatFitsIsUnchanged) {
  QualityPreset p = resolveBoardConfig("generic-mesa").preset("high");
  const QualityPreset before = p;
  EXPECT_TRUE(fitPresetToLimits(&p, limitsOf(16384, true, "llvmpipe")).empty());
  EXPECT_EQ(p.light_map_size, before.light_map_size);
  EXPECT_EQ(p.shadow_map_size, before.shadow_map_size);
}

TEST(FitToLimits, MapsLargerThanMaxTextureSizeAreLoweredWithOneLineEach) {
  QualityPreset p = resolveBoardConfig("jetson-orin-nano").preset("ultra");
  const std::vector<std::string> w = fitPresetToLimits(&p, limitsOf(4096, true, "V3D 4.2"));
  ASSERT_EQ(w.size(), 1u);
  EXPECT_EQ(w[0],
            "preset 'ultra': light_map_size lowered from 8192 to 4096: GL_MAX_TEXTURE_SIZE is "
            "4096 on \"V3D 4.2\"");
  EXPECT_EQ(p.light_map_size, 4096);
  EXPECT_EQ(p.shadow_map_size, 4096);
}

TEST(FitToLimits, NonPowerOfTwoLimitRoundsDown) {
  QualityPreset p = resolveBoardConfig("generic-mesa").preset("high");
  const std::vector<std::string> w = fitPresetToLimits(&p, limitsOf(1500, true, ""));
  ASSERT_EQ(w.size(), 1u);
  EXPECT_EQ(p.light_map_size, 1024);
  EXPECT_EQ(p.shadow_map_size, 1024);
  EXPECT_EQ(w[0],
            "preset 'high': shadow_map_size lowered from 2048 to 1024: GL_MAX_TEXTURE_SIZE is "
            "1500");
}

TEST(FitToLimits, Rgba16fWithoutFloatTargetsFallsToRgba8) {
  BoardConfig b = resolveBoardConfig("rk3588");
  const std::vector<std::string> w = fitBoardToLimits(&b, limitsOf(16384, false, "Mali-G610"));
  ASSERT_EQ(w.size(), 1u);
  EXPECT_EQ(w[0],
            "board 'rk3588': light_map_format lowered from rgba16f to rgba8: RGBA16F is not "
            "colour-renderable on \"Mali-G610\" (no EXT_color_buffer_half_float or "
            "EXT_color_buffer_float)");
  EXPECT_EQ(b.light_map_format, LightMapFormatPreference::kRgba8);
}

TEST(FitToLimits, AutoFormatIsTheRenderersChoiceNotAWarning) {
  BoardConfig b = resolveBoardConfig("generic-mesa");
  EXPECT_TRUE(fitBoardToLimits(&b, limitsOf(16384, false, "llvmpipe")).empty());
}

TEST(FitToLimits, BoardFitLowersEveryPreset) {
  BoardConfig b = resolveBoardConfig("jetson-orin-nano");
  const std::vector<std::string> w = fitBoardToLimits(&b, limitsOf(2048, true, "x"));
  for (const QualityPreset& p : b.presets) {
    EXPECT_LE(p.light_map_size, 2048) << p.name;
    EXPECT_LE(p.shadow_map_size, 2048) << p.name;
  }
  EXPECT_EQ(b.max_light_map_size, 2048);
  EXPECT_EQ(w.size(), 1u + 4u);  // max_light_map_size, then high's and ultra's two maps each
}

// --- msaa_samples: the final pass's sample count, a board-level key. ---------------------------

TEST(BadConfig, MsaaSamplesNotASampleCount) {
  Json j = genericMesa();
  j["msaa_samples"] = 3;
  EXPECT_EQ(errorOf(j),
            "board_configs/rpi4.json: msaa_samples: 3 is not a sample count (allowed: 1, 2, 4, 8, "
            "16; 1 is off)");
}

TEST(BadConfig, MsaaSamplesOutOfRange) {
  Json j = genericMesa();
  j["msaa_samples"] = 32;
  EXPECT_EQ(errorOf(j), "board_configs/rpi4.json: msaa_samples: 32 is out of range [1, 16]");
  j["msaa_samples"] = 0;
  EXPECT_EQ(errorOf(j), "board_configs/rpi4.json: msaa_samples: 0 is out of range [1, 16]");
}

TEST(BadConfig, MsaaSamplesOfWrongType) {
  Json j = genericMesa();
  j["msaa_samples"] = "4x";
  EXPECT_EQ(errorOf(j),
            "board_configs/rpi4.json: msaa_samples: expected an integer in [1, 16], got a string "
            "\"4x\"");
}

TEST(MsaaSamples, AbsentMeansOffAndEveryValidCountParses) {
  Json j = genericMesa();
  j.erase("msaa_samples");
  j["provenance"]["verified"].erase(std::find(j["provenance"]["verified"].begin(),
                                              j["provenance"]["verified"].end(), "msaa_samples"));
  EXPECT_EQ(parseBoardConfig(j.dump(), "old.json").msaa_samples, 1);
  for (int samples : {1, 2, 4, 8, 16}) {
    j["msaa_samples"] = samples;
    EXPECT_EQ(parseBoardConfig(j.dump(), "any.json").msaa_samples, samples);
  }
}

TEST(MsaaSamples, ShippedBoardsChooseThemAndSayWhy) {
  const std::map<std::string, int> expected = {
      {"generic-mesa", 4}, {"imx8mp", 2}, {"jetson-orin-nano", 4},
      {"rk3588", 4},       {"rpi4", 4},   {"rpi5", 4}};
  for (const BoardConfig& b : shippedBoards()) {
    SCOPED_TRACE(b.name);
    EXPECT_EQ(b.msaa_samples, expected.at(b.name));
    EXPECT_NE(b.provenance.notes.find("msaa_samples " + std::to_string(b.msaa_samples) + ":"),
              std::string::npos)
        << "the notes say why";
    RenderSettings s;
    applyBoard(b, &s);
    EXPECT_EQ(s.msaa_samples, b.msaa_samples);
  }
}

TEST(FitToLimits, MsaaIsLoweredToWhatTheColourFormatTakes) {
  EXPECT_EQ(fitMsaaSamples(4, {4}), 4);
  EXPECT_EQ(fitMsaaSamples(2, {4}), 1);  // llvmpipe: 4x only, and 2 must not become 4
  EXPECT_EQ(fitMsaaSamples(16, {2, 4, 8}), 8);
  EXPECT_EQ(fitMsaaSamples(8, {2, 4}), 4);
  EXPECT_EQ(fitMsaaSamples(1, {2, 4}), 1);
  EXPECT_EQ(fitMsaaSamples(4, {}), 1);
  BoardConfig b = resolveBoardConfig("generic-mesa");
  b.msaa_samples = 8;
  const std::vector<std::string> w = fitBoardToLimits(&b, {16384, true, "llvmpipe", 4, {4}});
  ASSERT_EQ(w.size(), 1u);
  EXPECT_EQ(w[0],
            "board 'generic-mesa': msaa_samples lowered from 8 to 4: RGBA8 renderbuffers take 4 "
            "samples (GL_MAX_SAMPLES 4) on \"llvmpipe\"");
  EXPECT_EQ(b.msaa_samples, 4);
  // Limits that do not know the sample counts leave the board as it is.
  b.msaa_samples = 16;
  EXPECT_TRUE(fitBoardToLimits(&b, limitsOf(16384, true, "x")).empty());
  EXPECT_EQ(b.msaa_samples, 16);
}

// --- The scene a kiosk shows: scene, sidecar, asset_roots -----------------------------------

TEST(ShippedBoards, NameNoScene) {
  for (const BoardConfig& b : shippedBoards()) {
    SCOPED_TRACE(b.source);
    EXPECT_EQ(b.scene.path, "");
    EXPECT_EQ(b.scene.sidecar, "");
    EXPECT_TRUE(b.scene.asset_roots.empty());
  }
}

TEST_F(BoardFile, ScenePathsAreRelativeToTheBoardFilesFolder) {
  Json j = genericMesa();
  j["scene"] = "heads/visitor.glb";
  j["sidecar"] = "../maps/visitor.skin.json";
  j["asset_roots"] = {"maps", "/srv/shared/textures"};
  std::filesystem::create_directories(dir_ / "etc");
  write("etc/board.json", j.dump(2));
  const BoardConfig b = loadBoardConfig(path("etc/board.json"));
  EXPECT_EQ(b.scene.path, (dir_ / "etc/heads/visitor.glb").string());
  EXPECT_EQ(b.scene.sidecar, (dir_ / "maps/visitor.skin.json").string());
  EXPECT_EQ(b.scene.asset_roots,
            (std::vector<std::string>{(dir_ / "etc/maps").string(), "/srv/shared/textures"}));
}

TEST_F(BoardFile, RelativeBoardPathStillGivesAbsoluteScenePaths) {
  Json j = genericMesa();
  j["scene"] = "head.glb";
  write("board.json", j.dump(2));
  const std::filesystem::path before = std::filesystem::current_path();
  std::filesystem::current_path(dir_);
  const BoardConfig b = loadBoardConfig("board.json");
  std::filesystem::current_path(before);
  // The kiosk may change folder later (the systemd unit runs in /): the path must not depend
  // on it.
  EXPECT_EQ(b.scene.path, (dir_ / "head.glb").string());
}

TEST_F(BoardFile, BuiltinSceneNamesAreNotPaths) {
  Json j = genericMesa();
  j["scene"] = "builtin:slab";
  write("board.json", j.dump(2));
  EXPECT_EQ(loadBoardConfig(path("board.json")).scene.path, "builtin:slab");
}

TEST(BoardScene, ParsedTextKeepsPathsAsWritten) {
  Json j = genericMesa();
  j["scene"] = "heads/visitor.glb";
  const BoardConfig b = parseBoardConfig(j.dump(2), "board.json");
  EXPECT_EQ(b.scene.path, "heads/visitor.glb");
  EXPECT_EQ(b.scene.sidecar, "");
}

TEST(BoardScene, WrongTypesAreRefusedByKey) {
  Json j = genericMesa();
  j["scene"] = 3;
  EXPECT_EQ(errorOf(j, "b.json"), "b.json: scene: expected a string, got a number 3");
  j = genericMesa();
  j["scene"] = "";
  EXPECT_EQ(errorOf(j, "b.json"), "b.json: scene: path is empty");
  j = genericMesa();
  j["scene"] = "a.glb";
  j["asset_roots"] = "maps";
  EXPECT_EQ(errorOf(j, "b.json"),
            "b.json: asset_roots: expected an array of strings, got a string");
  j["asset_roots"] = {"maps", false};
  EXPECT_EQ(errorOf(j, "b.json"), "b.json: asset_roots[1]: expected a string, got a boolean false");
  j["asset_roots"] = {"maps", ""};
  EXPECT_EQ(errorOf(j, "b.json"), "b.json: asset_roots[1]: path is empty");
}

TEST(BoardScene, SidecarNeedsAScene) {
  Json j = genericMesa();
  j["sidecar"] = "visitor.skin.json";
  EXPECT_EQ(errorOf(j, "b.json"),
            "b.json: sidecar: given without scene (a side-car describes the scene's file)");
}

TEST(BoardScene, AtMostSixteenAssetRoots) {
  Json j = genericMesa();
  j["scene"] = "a.glb";
  j["asset_roots"] = Json::array();
  for (std::size_t i = 0; i < kMaxBoardAssetRoots; ++i) j["asset_roots"].push_back("r");
  EXPECT_EQ(errorOf(j, "b.json"), "(no error)");
  j["asset_roots"].push_back("r");
  EXPECT_EQ(errorOf(j, "b.json"), "b.json: asset_roots: 17 folders, over the limit of 16");
}

TEST(BoardScene, UnknownKeysNextToThemAreStillRefused) {
  Json j = genericMesa();
  j["scene"] = "a.glb";
  j["scenes"] = "b.glb";
  EXPECT_NE(errorOf(j, "b.json").find("scenes"), std::string::npos) << errorOf(j, "b.json");
}

}  // namespace
}  // namespace skin
