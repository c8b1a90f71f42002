#include "config/render_settings.hpp"

namespace skin {

const char* techniqueName(Technique t) {
  switch (t) {
    case Technique::kTextureSpace:
      return "texture-space";
    case Technique::kPlain:
      return "plain";
    case Technique::kPreintegrated:
      return "preintegrated";
  }
  return "?";
}

bool parseTechnique(const std::string& text, Technique* out) {
  if (text == "texture-space") {
    *out = Technique::kTextureSpace;
  } else if (text == "plain") {
    *out = Technique::kPlain;
  } else if (text == "preintegrated") {
    *out = Technique::kPreintegrated;
  } else {
    return false;
  }
  return true;
}

const char* lightMapFormatPreferenceName(LightMapFormatPreference f) {
  switch (f) {
    case LightMapFormatPreference::kAuto:
      return "auto";
    case LightMapFormatPreference::kRgba16f:
      return "rgba16f";
    case LightMapFormatPreference::kRgba8:
      return "rgba8";
  }
  return "?";
}

bool parseLightMapFormatPreference(const std::string& text, LightMapFormatPreference* out) {
  if (text == "auto") {
    *out = LightMapFormatPreference::kAuto;
  } else if (text == "rgba16f") {
    *out = LightMapFormatPreference::kRgba16f;
  } else if (text == "rgba8") {
    *out = LightMapFormatPreference::kRgba8;
  } else {
    return false;
  }
  return true;
}

bool isValidMsaaSamples(int samples) {
  return samples == 1 || samples == 2 || samples == 4 || samples == 8 || samples == 16;
}

int fitMsaaSamples(int requested, const std::vector<int>& supported) {
  int fitted = 1;
  for (int count : supported) {
    if (count <= requested && count > fitted) fitted = count;
  }
  return fitted;
}

}  // namespace skin
