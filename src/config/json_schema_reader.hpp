// A reader for JSON files checked against a fixed schema: typed getters that fail with one
// line "<source>: <key path>: <what was expected>, got <what the file has>", and a parse that
// rejects a key written twice. Which keys and ranges a file has is the caller's (the board
// file's schema is in board_config.cpp). Every failure throws ConfigError
// (config/board_config.hpp).
#pragma once

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

namespace skin {

// ordered_json keeps the file's key order, so presets list in the order the author wrote them.
using Json = nlohmann::ordered_json;

// Walks one document; every failure is a ConfigError "<source>: <key path>: <what>".
class SchemaReader {
 public:
  explicit SchemaReader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const std::string& path, const std::string& what) const;

  void requireObject(const Json& j, const std::string& path) const;

  // Rejects keys outside `allowed`, naming the ones that are.
  void checkKeys(const Json& obj, const std::string& path,
                 const std::vector<std::string>& allowed) const;

  const Json& require(const Json& obj, const std::string& path, const std::string& key,
                      const std::string& expected) const;

  int getInt(const Json& obj, const std::string& path, const std::string& key, int lo,
             int hi) const;
  int getIntOr(const Json& obj, const std::string& path, const std::string& key, int lo, int hi,
               int fallback) const;
  int checkInt(const Json& j, const std::string& path, int lo, int hi) const;

  // Texture sizes: a power of two so mip chains and the blur's texel steps stay exact.
  int getPowerOfTwo(const Json& obj, const std::string& path, const std::string& key, int lo,
                    int hi) const;

  float getNumber(const Json& obj, const std::string& path, const std::string& key, double lo,
                  double hi) const;

  bool getBool(const Json& obj, const std::string& path, const std::string& key) const;
  bool getBoolOr(const Json& obj, const std::string& path, const std::string& key,
                 bool fallback) const;
  bool checkBool(const Json& j, const std::string& path) const;

  std::string getString(const Json& obj, const std::string& path, const std::string& key) const;
  std::string getStringOr(const Json& obj, const std::string& path, const std::string& key,
                          const std::string& fallback) const;
  std::string checkString(const Json& j, const std::string& path) const;

  // A string from a closed set; returns its index in `choices`. A null `fallback` makes the
  // key required.
  size_t getChoice(const Json& obj, const std::string& path, const std::string& key,
                   const std::vector<std::string>& choices, const std::string* fallback) const;

  std::vector<std::string> getStringList(const Json& obj, const std::string& path,
                                         const std::string& key, bool required) const;

  // The pieces of the messages, for a caller's own checks.
  static std::string joinPath(const std::string& path, const std::string& key);  // "a.b"
  static std::string join(const std::vector<std::string>& items, const char* sep = ", ");
  static std::string range(long long lo, long long hi);  // "[lo, hi]"
  static std::string typeOf(const Json& j);              // "a string", "an array", ...
  // A value as it appears in the file, shortened so the error stays one line.
  static std::string shown(const Json& j);

 private:
  std::string source_;
};

// nlohmann keeps the last of two equal keys silently; a file with a key written twice is almost
// always an edit gone wrong, so it is rejected while parsing. Arrays and objects nested more than
// `max_depth` deep are refused as they open, so the document built never holds more levels (a
// file of 200,000 '[' costs what `max_depth` of them do). Bad JSON fails through `reader`.
Json parseRejectingDuplicates(const std::string& text, const SchemaReader& reader, int max_depth);

}  // namespace skin
