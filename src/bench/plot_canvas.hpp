// A small RGB canvas for the bench's trade picture: dots, lines, rectangles and text in a
// built-in 5x7 bitmap font, so the tool draws its own PNG with no plotting package installed.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace skin {

struct Rgb {
  std::uint8_t r, g, b;
};

class PlotCanvas {
 public:
  PlotCanvas(int width, int height, Rgb background);

  int width() const { return width_; }
  int height() const { return height_; }
  Rgb pixel(int x, int y) const;
  void set(int x, int y, Rgb c);                         // ignores points outside
  void fillRect(int x0, int y0, int x1, int y1, Rgb c);  // inclusive corners, any order
  void line(int x0, int y0, int x1, int y1, Rgb c, int thickness = 1);
  void disc(int cx, int cy, int radius, Rgb c);
  void ring(int cx, int cy, int radius, Rgb c, int thickness = 2);
  // Text in the 5x7 font, each glyph cell 6x8 pixels times `scale`; (x, y) is the top left.
  // Lower case is drawn as upper case; a character the font lacks is a hollow box.
  void text(int x, int y, const std::string& s, Rgb c, int scale = 1);
  // Rotated a quarter turn counter-clockwise (y-axis titles); (x, y) is the bottom left.
  void textVertical(int x, int y, const std::string& s, Rgb c, int scale = 1);
  static int textWidth(const std::string& s, int scale = 1) {
    return static_cast<int>(s.size()) * 6 * scale;
  }
  static int textHeight(int scale = 1) { return 8 * scale; }

  // RGBA8, row 0 at the top, for writePng.
  std::vector<std::uint8_t> rgba() const;

 private:
  int width_;
  int height_;
  std::vector<Rgb> pixels_;
};

// The glyph rows of `c` ('#' set, '.' clear), 7 strings of 5; null when the font lacks it.
const char* const* bitmapGlyph(char c);

}  // namespace skin
