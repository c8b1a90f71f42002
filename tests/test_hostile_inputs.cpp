// Files an attacker would write (issue 15's table and its variations), each run through
// `skinrender render --scene FILE` as a child process: refused with exit code 2, one line that
// names the cause, and a peak resident size (wait4's ru_maxrss) under 256 MB — the memory
// budget and the URI rules act before anything the file declares is allocated or read.
// Peak RSS is not asserted under AddressSanitizer, whose quarantine keeps freed memory
// resident. Time is not asserted: scripts/hostile_refusal_times.sh reports it.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "base/image_io.hpp"
#include "sanitizer.hpp"

namespace skin {
namespace {

using json = nlohmann::json;

constexpr long kMaxPeakRssKib = 256 * 1024;
// A Raspberry Pi 4 with 4 GB: a quarter of its MemTotal. Stated, so that the refusals do not
// depend on the RAM of the machine running the tests (the default budget is MemTotal / 4).
const char* const kBudgetMb = "1024";

struct ChildRun {
  int exit_code = -1;
  std::string output;     // stdout and stderr together
  long peak_rss_kib = 0;  // ru_maxrss of the child
};

// fork + exec + wait4, so the child's own peak RSS is measured (not the test's).
ChildRun runSkinrender(const std::vector<std::string>& args) {
  int pipe_fds[2];
  if (pipe(pipe_fds) != 0) return {};
  const pid_t pid = fork();
  if (pid == 0) {
    dup2(pipe_fds[1], STDOUT_FILENO);
    dup2(pipe_fds[1], STDERR_FILENO);
    close(pipe_fds[0]);
    close(pipe_fds[1]);
    alarm(120);  // a hang fails the test (SIGALRM) instead of wedging the suite
    std::vector<char*> argv;
    static std::string exe = SKINRENDER_EXE;
    argv.push_back(exe.data());
    std::vector<std::string> copy = args;
    for (std::string& a : copy) argv.push_back(a.data());
    argv.push_back(nullptr);
    execv(exe.c_str(), argv.data());
    _exit(127);
  }
  close(pipe_fds[1]);
  ChildRun run;
  char buffer[4096];
  ssize_t n;
  while ((n = read(pipe_fds[0], buffer, sizeof buffer)) > 0) run.output.append(buffer, n);
  close(pipe_fds[0]);
  int status = 0;
  struct rusage usage {};
  wait4(pid, &status, 0, &usage);
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
  run.peak_rss_kib = usage.ru_maxrss;
  return run;
}

class TempDir {
 public:
  TempDir() {
    char tmpl[] = "/tmp/skin_hostile_XXXXXX";
    path_ = mkdtemp(tmpl);
  }
  ~TempDir() {
    if (!std::getenv("SKIN_HOSTILE_CASES")) std::system(("rm -rf '" + path_ + "'").c_str());
  }
  std::string write(const std::string& name, const std::string& bytes) const {
    const std::string p = path_ + "/" + name;
    std::ofstream(p, std::ios::binary) << bytes;
    return p;
  }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

std::string base64(const std::vector<std::uint8_t>& in) {
  static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (std::size_t i = 0; i < in.size(); i += 3) {
    const std::uint32_t n = (in[i] << 16) | (i + 1 < in.size() ? in[i + 1] << 8 : 0) |
                            (i + 2 < in.size() ? in[i + 2] : 0);
    out += k[(n >> 18) & 63];
    out += k[(n >> 12) & 63];
    out += i + 1 < in.size() ? k[(n >> 6) & 63] : '=';
    out += i + 2 < in.size() ? k[n & 63] : '=';
  }
  return out;
}

// A valid one-quad glTF (positions, UVs, 16-bit indices in one data: buffer); cases edit it.
json quadDoc() {
  const float pos[] = {0, 0, 0, 0.2f, 0, 0, 0.2f, 0.2f, 0, 0, 0.2f, 0};
  const float uv[] = {0, 1, 1, 1, 1, 0, 0, 0};
  const std::uint16_t idx[] = {0, 1, 2, 0, 2, 3};
  std::vector<std::uint8_t> bin(sizeof pos + sizeof uv + sizeof idx);
  std::memcpy(bin.data(), pos, sizeof pos);
  std::memcpy(bin.data() + sizeof pos, uv, sizeof uv);
  std::memcpy(bin.data() + sizeof pos + sizeof uv, idx, sizeof idx);
  json doc = {{"asset", {{"version", "2.0"}}}};
  doc["buffers"] = {
      {{"byteLength", bin.size()}, {"uri", "data:application/octet-stream;base64," + base64(bin)}}};
  doc["bufferViews"] = {
      {{"buffer", 0}, {"byteOffset", 0}, {"byteLength", sizeof pos}},
      {{"buffer", 0}, {"byteOffset", sizeof pos}, {"byteLength", sizeof uv}},
      {{"buffer", 0}, {"byteOffset", sizeof pos + sizeof uv}, {"byteLength", sizeof idx}}};
  doc["accessors"] = {
      {{"bufferView", 0}, {"componentType", 5126}, {"type", "VEC3"}, {"count", 4}},
      {{"bufferView", 1}, {"componentType", 5126}, {"type", "VEC2"}, {"count", 4}},
      {{"bufferView", 2}, {"componentType", 5123}, {"type", "SCALAR"}, {"count", 6}}};
  doc["meshes"] = {
      {{"primitives", {{{"attributes", {{"POSITION", 0}, {"TEXCOORD_0", 1}}}, {"indices", 2}}}}}};
  doc["nodes"] = {{{"mesh", 0}}};
  doc["scenes"] = {{{"nodes", {0}}}};
  doc["scene"] = 0;
  return doc;
}

// The quad with a base colour texture whose image is `image` (an images[] entry).
json texturedQuad(const json& image) {
  json doc = quadDoc();
  doc["images"] = {image};
  doc["textures"] = {{{"source", 0}}};
  doc["materials"] = {{{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}}}};
  doc["meshes"][0]["primitives"][0]["material"] = 0;
  return doc;
}

// A 1×1 PNG whose IHDR then claims `width` × `height` (stb reads the header, not the CRC).
std::vector<std::uint8_t> pngClaiming(std::uint32_t width, std::uint32_t height) {
  std::vector<std::uint8_t> png = encodePng(1, 1, 4, {1, 2, 3, 255});
  for (int i = 0; i < 4; ++i) {
    png[16 + i] = static_cast<std::uint8_t>(width >> (24 - 8 * i));
    png[20 + i] = static_cast<std::uint8_t>(height >> (24 - 8 * i));
  }
  return png;
}

// A JPEG of 21 bytes: SOI and a baseline SOF0 header claiming `width` × `height` × 3.
std::vector<std::uint8_t> jpegClaiming(std::uint16_t width, std::uint16_t height) {
  return {0xFF,
          0xD8,
          0xFF,
          0xC0,
          0x00,
          0x11,
          0x08,
          static_cast<std::uint8_t>(height >> 8),
          static_cast<std::uint8_t>(height),
          static_cast<std::uint8_t>(width >> 8),
          static_cast<std::uint8_t>(width),
          0x03,
          0x01,
          0x11,
          0x00,
          0x02,
          0x11,
          0x00,
          0x03,
          0x11,
          0x00};
}

std::string dataUri(const std::string& mime, const std::vector<std::uint8_t>& bytes) {
  return "data:" + mime + ";base64," + base64(bytes);
}

// With SKIN_HOSTILE_CASES=FILE, each case's arguments are appended to FILE (one line, tab
// separated, the case's name first) and the files are kept: scripts/hostile_refusal_times.sh
// times exactly these cases.
const char* casesFile() {
  return std::getenv("SKIN_HOSTILE_CASES");
}

void recordCase(const std::string& name, const std::vector<std::string>& args) {
  if (!casesFile()) return;
  std::ofstream out(casesFile(), std::ios::app);
  out << name;
  for (const std::string& a : args) out << '\t' << a;
  out << '\n';
}

// Runs the case and checks exit 2, one line naming the file that holds every part of
// `cause`, and the peak RSS.
void expectRefused(const std::string& scene, const std::vector<std::string>& cause,
                   std::vector<std::string> extra_args = {}) {
  std::vector<std::string> args = {"render",  "--scene", scene,      "--memory-budget",
                                   kBudgetMb, "--out",   "/dev/null"};
  args.insert(args.end(), extra_args.begin(), extra_args.end());
  recordCase(cause[0], args);
  const ChildRun run = runSkinrender(args);
  EXPECT_EQ(run.exit_code, 2) << run.output;
  std::vector<std::string> naming;  // lines that name the cause
  std::size_t at = 0;
  while (at < run.output.size()) {
    const std::size_t end = run.output.find('\n', at);
    const std::string line = run.output.substr(at, end == std::string::npos ? end : end - at);
    bool all = !line.empty();
    for (const std::string& part : cause) all = all && line.find(part) != std::string::npos;
    if (all) naming.push_back(line);
    if (end == std::string::npos) break;
    at = end + 1;
  }
  ASSERT_EQ(naming.size(), 1u) << "want one line holding every part of the cause in:\n"
                               << run.output;
  EXPECT_EQ(naming[0].rfind("skinrender: ", 0), 0u) << naming[0];
  if (!test::underAddressSanitizer()) {
    EXPECT_LT(run.peak_rss_kib, kMaxPeakRssKib) << naming[0];
  }
}

class Hostile : public ::testing::Test {
 protected:
  std::string write(const std::string& name, const json& doc) {
    return dir_.write(name, doc.dump());
  }
  TempDir dir_;
};

// --- the memory budget -------------------------------------------------------------------

TEST_F(Hostile, ZeroFilledAccessorsJustUnderTheCountLimit) {
  json doc = quadDoc();
  // No bufferView: zero-filled by the spec, so the file stays small while it declares
  // 149,999,999 vertices (NORMAL and TEXCOORD_0 as in the issue; POSITION too).
  doc["accessors"].push_back({{"componentType", 5126}, {"type", "VEC3"}, {"count", 149999999}});
  doc["accessors"].push_back({{"componentType", 5126}, {"type", "VEC2"}, {"count", 149999999}});
  doc["accessors"].push_back({{"componentType", 5126}, {"type", "VEC3"}, {"count", 149999999}});
  doc["meshes"][0]["primitives"][0] = {
      {"attributes", {{"POSITION", 5}, {"NORMAL", 3}, {"TEXCOORD_0", 4}}}};
  expectRefused(write("zero_filled.gltf", doc),
                {"zero_filled.gltf", "over the memory budget of 1024.0 MB",
                 "largest item: mesh 0 primitive 0 (149999999 vertices"});
}

TEST_F(Hostile, ZeroFilledAccessorsInstancedTenTimesAreDecodedOnce) {
  // 3M zero-filled vertices (103 MiB as Mesh stores them) placed by 10 nodes: the instances
  // share one decoded mesh, so the file stays within the budget and peak RSS of one copy, and
  // is refused for what it is (every triangle has zero area), not for copies it never makes.
  json doc = quadDoc();
  doc["accessors"].push_back({{"componentType", 5126}, {"type", "VEC3"}, {"count", 3000000}});
  doc["accessors"].push_back({{"componentType", 5126}, {"type", "VEC2"}, {"count", 3000000}});
  doc["meshes"][0]["primitives"][0] = {{"attributes", {{"POSITION", 3}, {"TEXCOORD_0", 4}}}};
  doc["nodes"] = json::array();
  doc["scenes"][0]["nodes"] = json::array();
  for (int i = 0; i < 10; ++i) {
    doc["nodes"].push_back({{"mesh", 0}});
    doc["scenes"][0]["nodes"].push_back(i);
  }
  expectRefused(write("copies.gltf", doc),
                {"copies.gltf", "mesh 0 primitive 0", "triangles are degenerate"});
}

TEST_F(Hostile, ImagesCopiedIntoEveryInstanceStillCount) {
  // A material's images are copied into each object that uses it: a 4096² PNG header (64 MiB
  // decoded) on a material placed by 20 nodes needs 23 copies, 1.5 GB, over the 1024 MB budget.
  json doc = quadDoc();
  doc["images"] = {{{"uri", dataUri("image/png", pngClaiming(4096, 4096))}}};
  doc["textures"] = {{{"source", 0}}};
  doc["materials"] = {{{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}}}};
  doc["meshes"][0]["primitives"][0]["material"] = 0;
  doc["nodes"] = json::array();
  doc["scenes"][0]["nodes"] = json::array();
  for (int i = 0; i < 20; ++i) {
    doc["nodes"].push_back({{"mesh", 0}});
    doc["scenes"][0]["nodes"].push_back(i);
  }
  expectRefused(write("image_copies.gltf", doc), {"image_copies.gltf", "over the memory budget",
                                                  "image 0 (4096x4096x4 decoded, 23 copies)"});
}

TEST_F(Hostile, HundredThousandNodesInstancingOneMesh) {
  json doc = quadDoc();
  doc["nodes"] = json::array();
  doc["scenes"][0]["nodes"] = json::array();
  for (int i = 0; i < 100000; ++i) {
    doc["nodes"].push_back({{"mesh", 0}});
    doc["scenes"][0]["nodes"].push_back(i);
  }
  expectRefused(write("instances.gltf", doc),
                {"instances.gltf", "100000 objects", "over the limit of 10000"});
  doc["nodes"].push_back({{"mesh", 0}});
  expectRefused(write("nodes.gltf", doc), {"nodes.gltf", "100001 nodes, over the limit of 100000"});
}

TEST_F(Hostile, ANodeListedAsEveryChildTwiceWouldInstanceExponentially) {
  // Node i has children [i+1, i+1]: 2^40 paths from 41 nodes, refused as a non-tree.
  json doc = quadDoc();
  doc["nodes"] = json::array();
  for (int i = 0; i < 40; ++i) doc["nodes"].push_back({{"children", {i + 1, i + 1}}});
  doc["nodes"].push_back({{"mesh", 0}});
  expectRefused(write("dag.gltf", doc),
                {"dag.gltf", "node 1 is a child of node 0 and of node 0", "must be a tree"});
}

TEST_F(Hostile, DeepNodeNesting) {
  // A chain of 100,000 nodes: flat in the JSON (children are indices), deep as a tree.
  json doc = quadDoc();
  doc["nodes"] = json::array();
  for (int i = 0; i + 1 < 100000; ++i) doc["nodes"].push_back({{"children", {i + 1}}});
  doc["nodes"].push_back({{"mesh", 0}});
  expectRefused(write("deep.gltf", doc), {"deep.gltf", "hierarchy deeper than 64 levels"});
}

TEST_F(Hostile, HugeDeclaredImagesInTinyHeaders) {
  // 16384² RGBA is at the pixel limit (so not refused by it): 1 GiB decoded, three copies.
  expectRefused(
      write("png.gltf", texturedQuad({{"uri", dataUri("image/png", pngClaiming(16384, 16384))}})),
      {"png.gltf", "over the memory budget", "image 0 (16384x16384x4 decoded"});
  expectRefused(write("jpeg.gltf",
                      texturedQuad({{"uri", dataUri("image/jpeg", jpegClaiming(16384, 16384))}})),
                {"jpeg.gltf", "over the memory budget", "image 0 (16384x16384x3 decoded"});
  expectRefused(
      write("big.gltf", texturedQuad({{"uri", dataUri("image/png", pngClaiming(100000, 100000))}})),
      {"big.gltf", "image 0: cannot decode"});  // stb refuses over 2^30 bytes
  expectRefused(write("wide.gltf",
                      texturedQuad({{"uri", dataUri("image/jpeg", jpegClaiming(16385, 16384))}})),
                {"wide.gltf", "image 0: 16385x16384 is over the limit"});
}

TEST_F(Hostile, HugeBuffers) {
  // Two external buffers inside the folder, each under the 1 GiB file limit, that declare
  // (and hold, sparsely) 1.8 GB together.
  json doc = quadDoc();
  ASSERT_EQ(truncate(dir_.write("huge.bin", "").c_str(), 900000000), 0);
  doc["buffers"].push_back({{"byteLength", 900000000}, {"uri", "huge.bin"}});
  doc["buffers"].push_back({{"byteLength", 900000000}, {"uri", "huge.bin"}});
  expectRefused(write("buffer.gltf", doc), {"buffer.gltf", "over the memory budget",
                                            "largest item: buffer 1 (byteLength 900000000)"});
}

// --- files outside the model's folder ---------------------------------------------------

TEST_F(Hostile, ImageAndBufferUrisThatLeaveTheFolder) {
  const struct {
    const char* uri;
    const char* why;
  } image_cases[] = {
      {"../../../../etc/hostname", "outside the model's folder"},
      {"%2e%2e/%2e%2e/%2e%2e/%2e%2e/etc/hostname", "outside the model's folder"},
      {"sub/../../../../../etc/hostname", "outside the model's folder"},
      {"/etc/hostname", "is an absolute path"},
      {"file:///etc/hostname", "names a scheme (file:)"},
      {"http://example.com/a.png", "names a scheme (http:)"},
      {"%zz.png", "is not a valid URI"},
  };
  int i = 0;
  for (const auto& c : image_cases) {
    SCOPED_TRACE(c.uri);
    const std::string name = "image_uri_" + std::to_string(i++) + ".gltf";
    expectRefused(write(name, texturedQuad({{"uri", c.uri}})),
                  {name, "image 0: URI '" + std::string(c.uri) + "'", c.why});
  }
  json doc = quadDoc();
  doc["buffers"][0]["uri"] = "../../../../proc/self/environ";
  expectRefused(write("buffer_uri.gltf", doc),
                {"buffer_uri.gltf", "buffer 0: URI '../../../../proc/self/environ'",
                 "resolves to '/proc/", "outside the model's folder"});
  doc["buffers"][0] = {{"byteLength", 3}, {"uri", "data:application/octet-stream;base64,@@@@"}};
  expectRefused(write("bad_data.gltf", doc),
                {"bad_data.gltf", "buffer 0: URI 'data:application", "not base64"});
}

TEST_F(Hostile, ASymlinkInTheFolderThatPointsOutside) {
  ASSERT_EQ(symlink("/etc/passwd", (dir_.path() + "/link.png").c_str()), 0);
  expectRefused(write("link.gltf", texturedQuad({{"uri", "link.png"}})),
                {"link.gltf", "image 0: URI 'link.png' resolves to '/etc/passwd'"});
  // --asset-root names the folder explicitly: then the link is followed (and /etc/passwd is
  // refused for what it is, not a PNG).
  const ChildRun run = runSkinrender({"render", "--scene", dir_.path() + "/link.gltf",
                                      "--asset-root", "/etc", "--out", "/dev/null"});
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_EQ(run.output.find("outside the model's folder"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("image 0"), std::string::npos) << run.output;
}

TEST_F(Hostile, SidecarMapsThatLeaveTheSidecarsFolder) {
  const std::string scene = write("quad.gltf", quadDoc());
  dir_.write("quad.skin.json", R"({"meshes": {"*": {"base_color": "../../../../etc/hostname"}}})");
  expectRefused(scene, {"quad.skin.json", "base_color",
                        "'../../../../etc/hostname' resolves to "
                        "'/etc/hostname', outside the side-car's folder"});
  dir_.write("quad.skin.json", R"({"meshes": {"*": {"base_color": "/etc/hostname"}}})");
  expectRefused(scene, {"quad.skin.json",
                        "'/etc/hostname' resolves to '/etc/hostname', "
                        "outside the side-car's folder"});
}

}  // namespace
}  // namespace skin
