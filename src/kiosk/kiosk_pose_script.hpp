// A kiosk's scripted motion: timestamped camera and light keys, linearly interpolated. Pure
// functions, no GL, so the interpolation is testable on its own.
//
// File: one key per line, `#` comments and blank lines ignored:
//   <time_s> <orbit_deg> <elevation_deg> <distance_m> <light_azimuth_deg> <light_elevation_deg>
// Times start at 0 and increase strictly. The script repeats after its last key (a kiosk runs
// forever): make the last key equal the first for a seamless loop. One key holds still.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include <glm/glm.hpp>

namespace skin {

struct PoseKey {
  double time_s = 0.0;
  double orbit_deg = 0.0;  // around the vertical axis; 0 looks at the face
  double elevation_deg = 0.0;
  double distance_m = 0.6;
  double light_azimuth_deg = 0.0;  // 0: the light comes from the face's side (+Z)
  double light_elevation_deg = 0.0;
};

// Throws std::invalid_argument "<source>:<line>: <what is wrong>".
std::vector<PoseKey> parsePoseScript(const std::string& text, const std::string& source);
std::vector<PoseKey> loadPoseScript(const std::string& path);

// The pose at `time_s`, wrapped into the script's length; angles interpolate as plain numbers
// (a key at 350 then one at 370 turns 20 degrees, not 340 back).
PoseKey samplePoseScript(const std::vector<PoseKey>& keys, double time_s);

// Unit direction towards a light at this azimuth (around +Y, 0 = +Z) and elevation.
glm::vec3 lightDirectionFrom(double azimuth_deg, double elevation_deg);

}  // namespace skin
