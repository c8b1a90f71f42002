#include "reference/reference_cache.hpp"

#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "base/atomic_file.hpp"

namespace skin {
namespace {

constexpr char kMagic[8] = {'S', 'K', 'I', 'N', 'R', 'E', 'F', '1'};

struct Header {
  char magic[8];
  std::uint64_t key;
  std::int32_t width;
  std::int32_t height;
  std::uint64_t surface_samples;
  double compute_seconds;
};

std::size_t pixelCount(const Header& h) {
  return static_cast<std::size_t>(h.width) * static_cast<std::size_t>(h.height);
}

}  // namespace

std::string referenceCachePath(const std::string& dir, std::uint64_t key, int width, int height) {
  char name[64];
  std::snprintf(name, sizeof(name), "reference-%016llx-%dx%d.bin",
                static_cast<unsigned long long>(key), width, height);
  return (std::filesystem::path(dir) / name).string();
}

bool loadCachedReference(const std::string& path, std::uint64_t key, ReferenceImage* image) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  Header h{};
  if (!in.read(reinterpret_cast<char*>(&h), sizeof(h))) return false;
  if (std::memcmp(h.magic, kMagic, sizeof(kMagic)) != 0 || h.key != key || h.width <= 0 ||
      h.height <= 0 || h.width > 65536 || h.height > 65536) {
    return false;
  }
  const std::size_t n = pixelCount(h);
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  if (ec || size != sizeof(Header) + n * (3 * sizeof(float) + 4 + 1)) return false;
  ReferenceImage result;
  result.width = h.width;
  result.height = h.height;
  result.key = h.key;
  result.surface_samples = h.surface_samples;
  result.compute_seconds = h.compute_seconds;
  result.linear_rgb.resize(3 * n);
  result.srgb_rgba.resize(4 * n);
  result.mask.resize(n);
  if (!in.read(reinterpret_cast<char*>(result.linear_rgb.data()),
               static_cast<std::streamsize>(result.linear_rgb.size() * sizeof(float))) ||
      !in.read(reinterpret_cast<char*>(result.srgb_rgba.data()),
               static_cast<std::streamsize>(result.srgb_rgba.size())) ||
      !in.read(reinterpret_cast<char*>(result.mask.data()),
               static_cast<std::streamsize>(result.mask.size()))) {
    return false;
  }
  *image = std::move(result);
  return true;
}

std::string storeCachedReference(const std::string& path, const ReferenceImage& image) {
  const std::filesystem::path target(path);
  std::error_code ec;
  std::filesystem::create_directories(target.parent_path(), ec);
  if (ec)
    return "reference cache: create_directories " + target.parent_path().string() + ": " +
           ec.message();
  Header h{};
  std::memcpy(h.magic, kMagic, sizeof(kMagic));
  h.key = image.key;
  h.width = image.width;
  h.height = image.height;
  h.surface_samples = image.surface_samples;
  h.compute_seconds = image.compute_seconds;
  std::string bytes(reinterpret_cast<const char*>(&h), sizeof(h));
  bytes.append(reinterpret_cast<const char*>(image.linear_rgb.data()),
               image.linear_rgb.size() * sizeof(float));
  bytes.append(reinterpret_cast<const char*>(image.srgb_rgba.data()), image.srgb_rgba.size());
  bytes.append(reinterpret_cast<const char*>(image.mask.data()), image.mask.size());
  // The temporary is named per process: parallel test runs may fill the same cache entry.
  const std::string temp = path + ".tmp." + std::to_string(::getpid());
  const AtomicWriteResult written = writeBytesAtomically(path, bytes.data(), bytes.size(), temp);
  const std::string why = std::strerror(written.error_number);
  switch (written.failed_step) {
    case AtomicWriteResult::Step::kNone:
      return {};
    case AtomicWriteResult::Step::kOpen:
      return "reference cache: open " + temp + ": " + why;
    case AtomicWriteResult::Step::kWrite:
    case AtomicWriteResult::Step::kClose:
      return "reference cache: write " + temp + ": " + why;
    case AtomicWriteResult::Step::kRename:
      return "reference cache: rename " + temp + " to " + path + ": " + why;
  }
  return {};
}

}  // namespace skin
