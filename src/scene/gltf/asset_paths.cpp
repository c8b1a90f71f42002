#include "scene/gltf/asset_paths.hpp"

#include <cctype>
#include <filesystem>
#include <system_error>

namespace skin::gltf {

namespace fs = std::filesystem;

namespace {

int hexValue(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

fs::path resolved(const fs::path& path) {
  std::error_code ec;
  fs::path out = fs::weakly_canonical(fs::absolute(path, ec), ec);
  if (ec) out = fs::absolute(path, ec).lexically_normal();
  return out;
}

// Component by component, so "/models/a" does not count as inside "/models/ab".
bool isInside(const fs::path& path, const fs::path& folder) {
  auto p = path.begin();
  for (auto f = folder.begin(); f != folder.end(); ++f, ++p) {
    if (f->empty()) continue;  // a trailing separator
    if (p == path.end() || *p != *f) return false;
  }
  return true;
}

}  // namespace

std::optional<std::string> urlDecode(const std::string& uri) {
  std::string out;
  out.reserve(uri.size());
  for (std::size_t i = 0; i < uri.size(); ++i) {
    if (uri[i] != '%') {
      out += uri[i];
      continue;
    }
    if (i + 2 >= uri.size()) return std::nullopt;
    const int hi = hexValue(uri[i + 1]), lo = hexValue(uri[i + 2]);
    if (hi < 0 || lo < 0) return std::nullopt;
    out += static_cast<char>(hi * 16 + lo);
    i += 2;
  }
  if (out.find('\0') != std::string::npos) return std::nullopt;
  return out;
}

bool dataUriDecodes(const std::string& uri, std::string* why) {
  const std::size_t comma = uri.find(',');
  if (comma == std::string::npos) {
    *why = "has no ',' before its data";
    return false;
  }
  const std::string header = uri.substr(0, comma);
  const std::string marker = ";base64";
  if (header.size() < marker.size() ||
      header.compare(header.size() - marker.size(), marker.size(), marker) != 0) {
    *why = "is not base64 (only base64 data: URIs are read)";
    return false;
  }
  std::size_t padding = 0, digits = 0;
  for (std::size_t i = comma + 1; i < uri.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(uri[i]);
    if (c == '=') {
      ++padding;
    } else if (padding == 0 && (std::isalnum(c) || c == '+' || c == '/')) {
      ++digits;
    } else {
      *why = "holds a character that is not base64 at offset " + std::to_string(i);
      return false;
    }
  }
  if (padding > 2 || (digits + padding) % 4 == 1) {
    *why = "has base64 text of a length that does not decode";
    return false;
  }
  return true;
}

std::vector<std::string> allowedFolders(const std::string& folder,
                                        const std::vector<std::string>& roots) {
  std::vector<std::string> out = {resolved(folder.empty() ? "." : folder).string()};
  for (const std::string& r : roots) out.push_back(resolved(r).string());
  return out;
}

std::optional<std::string> confinedPath(const std::string& path,
                                        const std::vector<std::string>& allowed,
                                        std::string* resolved_path) {
  const fs::path p = resolved(path);
  *resolved_path = p.string();
  for (const std::string& folder : allowed) {
    if (isInside(p, fs::path(folder))) return p.string();
  }
  return std::nullopt;
}

std::optional<std::string> resolveRelativeUri(const std::string& uri, const std::string& folder,
                                              const std::vector<std::string>& allowed,
                                              std::string* why) {
  const std::optional<std::string> decoded = urlDecode(uri);
  if (!decoded) {
    *why = "is not a valid URI (a '%' without two hex digits, or a NUL)";
    return std::nullopt;
  }
  // RFC 3986 scheme: a letter, then letters, digits, '+', '-', '.', then ':'.
  const std::size_t colon = decoded->find(':');
  if (colon != std::string::npos && colon > 0 &&
      std::isalpha(static_cast<unsigned char>((*decoded)[0]))) {
    bool scheme = true;
    for (std::size_t i = 1; i < colon; ++i) {
      const unsigned char c = static_cast<unsigned char>((*decoded)[i]);
      if (!std::isalnum(c) && c != '+' && c != '-' && c != '.') scheme = false;
    }
    if (scheme) {
      *why = "names a scheme (" + decoded->substr(0, colon + 1) +
             "); only relative paths inside the model's folder and data: URIs are read";
      return std::nullopt;
    }
  }
  if (decoded->empty()) {
    *why = "is empty";
    return std::nullopt;
  }
  if ((*decoded)[0] == '/' || (*decoded)[0] == '\\') {
    *why = "is an absolute path; only paths relative to the model's folder are read";
    return std::nullopt;
  }
  std::string resolved_path;
  const std::string joined = (folder.empty() ? std::string(".") : folder) + "/" + *decoded;
  std::optional<std::string> inside = confinedPath(joined, allowed, &resolved_path);
  if (!inside) {
    *why = "resolves to '" + resolved_path + "', outside the model's folder '" + allowed[0] +
           "' (--asset-root DIR allows another folder)";
  }
  return inside;
}

}  // namespace skin::gltf
