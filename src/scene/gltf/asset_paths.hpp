// Where a URI or a side-car path may lead: inside the model's (or side-car's) folder and the
// asset roots, after URL-decoding and symlink resolution (see "Files outside the model's
// folder" in gltf_loader.hpp).
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace skin::gltf {

// %XX decoded; nullopt when a '%' is not followed by two hex digits or the result holds NUL.
std::optional<std::string> urlDecode(const std::string& uri);

// True when a data: URI is "data:[<type>][;base64],<base64>" with valid base64 text (the only
// data: URIs tinygltf decodes); `why` says what is wrong otherwise.
bool dataUriDecodes(const std::string& uri, std::string* why);

// The folders a load may read from: `folder` and each root, canonical (symlinks resolved).
std::vector<std::string> allowedFolders(const std::string& folder,
                                        const std::vector<std::string>& roots);

// `path` with symlinks resolved (std::filesystem::weakly_canonical), when it lies in one of
// `allowed` (compared component by component); nullopt otherwise, with `resolved` set to the
// resolved path for the message.
std::optional<std::string> confinedPath(const std::string& path,
                                        const std::vector<std::string>& allowed,
                                        std::string* resolved);

// Checks a buffer or image URI of the file (not a data: URI) before anything reads it: the
// URL-decoded text must be a relative path without a scheme that resolves, from `folder`, into
// `allowed`. Returns the resolved path; on refusal, nullopt and the reason in `why`.
std::optional<std::string> resolveRelativeUri(const std::string& uri, const std::string& folder,
                                              const std::vector<std::string>& allowed,
                                              std::string* why);

}  // namespace skin::gltf
