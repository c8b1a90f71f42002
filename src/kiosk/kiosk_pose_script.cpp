#include "kiosk/kiosk_pose_script.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

namespace skin {

std::vector<PoseKey> parsePoseScript(const std::string& text, const std::string& source) {
  std::vector<PoseKey> keys;
  std::istringstream lines(text);
  std::string line;
  int number = 0;
  while (std::getline(lines, line)) {
    ++number;
    const std::size_t hash = line.find('#');
    if (hash != std::string::npos) line.erase(hash);
    std::istringstream fields(line);
    std::string first;
    if (!(fields >> first)) continue;
    const std::string where = source + ":" + std::to_string(number) + ": ";
    PoseKey key;
    std::istringstream time_field(first);
    std::string rest;
    if (!(time_field >> key.time_s) || (time_field >> rest) ||
        !(fields >> key.orbit_deg >> key.elevation_deg >> key.distance_m >> key.light_azimuth_deg >>
          key.light_elevation_deg)) {
      throw std::invalid_argument(where +
                                  "expected '<time_s> <orbit_deg> <elevation_deg> <distance_m> "
                                  "<light_azimuth_deg> <light_elevation_deg>'");
    }
    if (fields >> rest) throw std::invalid_argument(where + "unexpected '" + rest + "'");
    const double values[] = {key.time_s,     key.orbit_deg,         key.elevation_deg,
                             key.distance_m, key.light_azimuth_deg, key.light_elevation_deg};
    for (double v : values) {
      if (!std::isfinite(v)) throw std::invalid_argument(where + "values must be finite");
    }
    if (keys.empty() && key.time_s != 0.0) {
      throw std::invalid_argument(where + "the first key must be at time 0");
    }
    if (!keys.empty() && !(key.time_s > keys.back().time_s)) {
      throw std::invalid_argument(where + "time " + first + " does not increase");
    }
    if (!(key.distance_m > 0.0)) throw std::invalid_argument(where + "distance_m must be > 0");
    if (std::abs(key.elevation_deg) >= 90.0) {
      throw std::invalid_argument(where + "elevation_deg must lie inside (-90, 90)");
    }
    keys.push_back(key);
  }
  if (keys.empty()) throw std::invalid_argument(source + ": no pose keys");
  return keys;
}

std::vector<PoseKey> loadPoseScript(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument(path + ": cannot open the pose script");
  std::stringstream text;
  text << in.rdbuf();
  return parsePoseScript(text.str(), path);
}

PoseKey samplePoseScript(const std::vector<PoseKey>& keys, double time_s) {
  if (keys.size() == 1) return keys.front();
  const double length = keys.back().time_s;
  double t = std::fmod(time_s, length);
  if (t < 0.0) t += length;
  std::size_t i = 1;
  while (i + 1 < keys.size() && keys[i].time_s <= t) ++i;
  const PoseKey& a = keys[i - 1];
  const PoseKey& b = keys[i];
  const double s = (t - a.time_s) / (b.time_s - a.time_s);
  auto mix = [s](double x, double y) { return x + (y - x) * s; };
  PoseKey out;
  out.time_s = time_s;
  out.orbit_deg = mix(a.orbit_deg, b.orbit_deg);
  out.elevation_deg = mix(a.elevation_deg, b.elevation_deg);
  out.distance_m = mix(a.distance_m, b.distance_m);
  out.light_azimuth_deg = mix(a.light_azimuth_deg, b.light_azimuth_deg);
  out.light_elevation_deg = mix(a.light_elevation_deg, b.light_elevation_deg);
  return out;
}

glm::vec3 lightDirectionFrom(double azimuth_deg, double elevation_deg) {
  const double az = glm::radians(azimuth_deg);
  const double el = glm::radians(elevation_deg);
  return glm::normalize(glm::vec3(static_cast<float>(std::cos(el) * std::sin(az)),
                                  static_cast<float>(std::sin(el)),
                                  static_cast<float>(std::cos(el) * std::cos(az))));
}

}  // namespace skin
