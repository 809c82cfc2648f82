// A tiny software rasteriser for RGB frames: solid fills of convex polygons,
// discs, horizontal lines and text in a built-in 5x7 bitmap font. Enough to
// draw CartPole as Gymnasium draws it, with no graphics library. Pixels are
// covered when their centre lies inside a shape (no anti-aliasing), so the
// output is a pure function of the inputs.
#ifndef QPOLE_RENDER_RASTER_H_
#define QPOLE_RENDER_RASTER_H_

#include <cstdint>
#include <string>
#include <vector>

namespace qpole {

struct Rgb {
  uint8_t r = 0, g = 0, b = 0;
};

struct Point2 {
  double x = 0, y = 0;
};

// An H x W x 3 uint8 image, row-major, row 0 at the top.
class Image {
 public:
  // REQUIRES: width, height >= 1.
  Image(int width, int height, Rgb fill = {255, 255, 255});
  int width() const { return width_; }
  int height() const { return height_; }
  const std::vector<uint8_t>& pixels() const { return pixels_; }
  uint8_t* data() { return pixels_.data(); }
  Rgb At(int x, int y) const;
  void Set(int x, int y, Rgb c);  // ignores pixels outside the image

  // Fills the convex polygon with vertices `poly` (pixel coordinates, any
  // winding): every pixel whose centre (x + 0.5, y + 0.5) is inside.
  void FillConvexPolygon(const std::vector<Point2>& poly, Rgb c);
  // Fills the disc of radius r around (cx, cy): pixels whose centre is
  // within r.
  void FillDisc(double cx, double cy, double r, Rgb c);
  // Pixels x0..x1 (inclusive) of row y.
  void HLine(int x0, int x1, int y, Rgb c);
  // Draws `text` with its top-left corner at (x, y), each font pixel a
  // scale x scale block. Characters the font lacks are drawn as '?'.
  void DrawText(int x, int y, const std::string& text, int scale, Rgb c);

 private:
  int width_, height_;
  std::vector<uint8_t> pixels_;
};

// Width in pixels of `text` drawn at `scale` (6 font pixels per character,
// one of them spacing).
int TextWidth(const std::string& text, int scale);

}  // namespace qpole

#endif  // QPOLE_RENDER_RASTER_H_
