#include "config/json_schema_reader.hpp"

#include <algorithm>
#include <cstdio>
#include <set>

#include "config/config_error.hpp"

namespace skin {

namespace {

std::string formatNumber(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

bool isPowerOfTwo(int v) {
  return v > 0 && (v & (v - 1)) == 0;
}

}  // namespace

std::string SchemaReader::joinPath(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

std::string SchemaReader::join(const std::vector<std::string>& items, const char* sep) {
  std::string out;
  for (const std::string& item : items) {
    if (!out.empty()) out += sep;
    out += item;
  }
  return out;
}

std::string SchemaReader::shown(const Json& j) {
  std::string text = j.dump();
  if (text.size() > 40) text = text.substr(0, 37) + "...";
  return text;
}

void SchemaReader::fail(const std::string& path, const std::string& what) const {
  throw ConfigError(source_ + ": " + (path.empty() ? "" : path + ": ") + what);
}

void SchemaReader::requireObject(const Json& j, const std::string& path) const {
  if (!j.is_object()) fail(path, "expected an object, got " + typeOf(j));
}

void SchemaReader::checkKeys(const Json& obj, const std::string& path,
                             const std::vector<std::string>& allowed) const {
  for (const auto& item : obj.items()) {
    if (std::find(allowed.begin(), allowed.end(), item.key()) == allowed.end()) {
      fail(joinPath(path, item.key()), "unknown key (allowed here: " + join(allowed) + ")");
    }
  }
}

const Json& SchemaReader::require(const Json& obj, const std::string& path, const std::string& key,
                                  const std::string& expected) const {
  auto it = obj.find(key);
  if (it == obj.end()) fail(joinPath(path, key), "missing required key (" + expected + ")");
  return *it;
}

int SchemaReader::getInt(const Json& obj, const std::string& path, const std::string& key, int lo,
                         int hi) const {
  const std::string expected = "an integer in " + range(lo, hi);
  return checkInt(require(obj, path, key, expected), joinPath(path, key), lo, hi);
}

int SchemaReader::getIntOr(const Json& obj, const std::string& path, const std::string& key, int lo,
                           int hi, int fallback) const {
  auto it = obj.find(key);
  return it == obj.end() ? fallback : checkInt(*it, joinPath(path, key), lo, hi);
}

int SchemaReader::checkInt(const Json& j, const std::string& path, int lo, int hi) const {
  if (!j.is_number_integer())
    fail(path, "expected an integer in " + range(lo, hi) + ", got " + typeOf(j) + " " + shown(j));
  const long long v = j.get<long long>();
  if (v < lo || v > hi) fail(path, shown(j) + " is out of range " + range(lo, hi));
  return static_cast<int>(v);
}

int SchemaReader::getPowerOfTwo(const Json& obj, const std::string& path, const std::string& key,
                                int lo, int hi) const {
  const std::string expected = "a power of two in " + range(lo, hi);
  const Json& j = require(obj, path, key, expected);
  const int v = checkInt(j, joinPath(path, key), lo, hi);
  if (!isPowerOfTwo(v)) fail(joinPath(path, key), shown(j) + " is not " + expected);
  return v;
}

float SchemaReader::getNumber(const Json& obj, const std::string& path, const std::string& key,
                              double lo, double hi) const {
  const std::string r = "[" + formatNumber(lo) + ", " + formatNumber(hi) + "]";
  const Json& j = require(obj, path, key, "a number in " + r);
  if (!j.is_number()) {
    fail(joinPath(path, key), "expected a number in " + r + ", got " + typeOf(j) + " " + shown(j));
  }
  const double v = j.get<double>();
  if (!(v >= lo && v <= hi)) fail(joinPath(path, key), shown(j) + " is out of range " + r);
  return static_cast<float>(v);
}

bool SchemaReader::getBool(const Json& obj, const std::string& path, const std::string& key) const {
  return checkBool(require(obj, path, key, "true or false"), joinPath(path, key));
}

bool SchemaReader::getBoolOr(const Json& obj, const std::string& path, const std::string& key,
                             bool fallback) const {
  auto it = obj.find(key);
  return it == obj.end() ? fallback : checkBool(*it, joinPath(path, key));
}

bool SchemaReader::checkBool(const Json& j, const std::string& path) const {
  if (!j.is_boolean()) fail(path, "expected true or false, got " + typeOf(j) + " " + shown(j));
  return j.get<bool>();
}

std::string SchemaReader::getString(const Json& obj, const std::string& path,
                                    const std::string& key) const {
  return checkString(require(obj, path, key, "a string"), joinPath(path, key));
}

std::string SchemaReader::getStringOr(const Json& obj, const std::string& path,
                                      const std::string& key, const std::string& fallback) const {
  auto it = obj.find(key);
  return it == obj.end() ? fallback : checkString(*it, joinPath(path, key));
}

std::string SchemaReader::checkString(const Json& j, const std::string& path) const {
  if (!j.is_string()) fail(path, "expected a string, got " + typeOf(j) + " " + shown(j));
  return j.get<std::string>();
}

size_t SchemaReader::getChoice(const Json& obj, const std::string& path, const std::string& key,
                               const std::vector<std::string>& choices,
                               const std::string* fallback) const {
  const std::string expected = "one of " + join(choices);
  auto it = obj.find(key);
  std::string text;
  if (it == obj.end()) {
    if (fallback == nullptr) fail(joinPath(path, key), "missing required key (" + expected + ")");
    text = *fallback;
  } else {
    text = checkString(*it, joinPath(path, key));
  }
  auto found = std::find(choices.begin(), choices.end(), text);
  if (found == choices.end()) fail(joinPath(path, key), shown(Json(text)) + " is not " + expected);
  return static_cast<size_t>(found - choices.begin());
}

std::vector<std::string> SchemaReader::getStringList(const Json& obj, const std::string& path,
                                                     const std::string& key, bool required) const {
  auto it = obj.find(key);
  if (it == obj.end()) {
    if (required) fail(joinPath(path, key), "missing required key (an array of strings)");
    return {};
  }
  if (!it->is_array()) {
    fail(joinPath(path, key), "expected an array of strings, got " + typeOf(*it));
  }
  std::vector<std::string> out;
  for (size_t i = 0; i < it->size(); ++i) {
    out.push_back(checkString((*it)[i], joinPath(path, key) + "[" + std::to_string(i) + "]"));
  }
  return out;
}

std::string SchemaReader::range(long long lo, long long hi) {
  return "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
}

std::string SchemaReader::typeOf(const Json& j) {
  if (j.is_number_float()) return "a fractional number";
  if (j.is_number()) return "a number";
  if (j.is_string()) return "a string";
  if (j.is_boolean()) return "a boolean";
  if (j.is_null()) return "null";
  if (j.is_array()) return "an array";
  return "an object";
}

Json parseRejectingDuplicates(const std::string& text, const SchemaReader& reader, int max_depth) {
  struct Level {
    bool is_object;
    std::string path;
    std::set<std::string> keys;
    std::string last_key;
  };
  std::vector<Level> stack;
  auto childPath = [&stack]() -> std::string {
    if (stack.empty()) return "";
    const Level& parent = stack.back();
    return parent.is_object ? SchemaReader::joinPath(parent.path, parent.last_key)
                            : parent.path + "[]";
  };
  // Checked before the level's path is built: the paths of n nested arrays hold n² characters.
  auto checkDepth = [&]() {
    if (stack.size() >= static_cast<std::size_t>(max_depth)) {
      reader.fail("", "JSON nests arrays and objects deeper than " + std::to_string(max_depth) +
                          " levels (the limit for this file)");
    }
  };
  Json::parser_callback_t callback = [&](int, Json::parse_event_t event, Json& parsed) {
    switch (event) {
      case Json::parse_event_t::object_start:
        checkDepth();
        stack.push_back({true, childPath(), {}, {}});
        break;
      case Json::parse_event_t::array_start:
        checkDepth();
        stack.push_back({false, childPath(), {}, {}});
        break;
      case Json::parse_event_t::object_end:
      case Json::parse_event_t::array_end:
        if (!stack.empty()) stack.pop_back();
        break;
      case Json::parse_event_t::key: {
        Level& level = stack.back();
        level.last_key = parsed.get<std::string>();
        if (!level.keys.insert(level.last_key).second) {
          reader.fail(SchemaReader::joinPath(level.path, level.last_key),
                      "key appears twice in one object");
        }
        break;
      }
      case Json::parse_event_t::value:
        break;
    }
    return true;
  };
  try {
    return Json::parse(text, callback);
  } catch (const Json::parse_error& e) {
    // e.what() is "[json.exception.parse_error.101] parse error at line 3, column 5: ..."
    std::string what = e.what();
    const size_t close = what.find("] ");
    if (close != std::string::npos) what = what.substr(close + 2);
    reader.fail("", "invalid JSON: " + what);
  }
}

}  // namespace skin
