#pragma once

// Reads a PNG back, so that tests check pictures by their pixels.

#include <cairo.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <string>

namespace jig::test {

class PngPixels {
 public:
  explicit PngPixels(const std::string& path)
      : surface_(cairo_image_surface_create_from_png(path.c_str())) {
    if (cairo_surface_status(surface_) != CAIRO_STATUS_SUCCESS) {
      cairo_surface_destroy(surface_);
      throw std::runtime_error("cannot read " + path);
    }
  }
  ~PngPixels() { cairo_surface_destroy(surface_); }
  PngPixels(const PngPixels&) = delete;
  PngPixels& operator=(const PngPixels&) = delete;

  int width() const { return cairo_image_surface_get_width(surface_); }
  int height() const { return cairo_image_surface_get_height(surface_); }
  /** 0xRRGGBB of pixel (x, y). */
  std::uint32_t At(int x, int y) const {
    const unsigned char* data = cairo_image_surface_get_data(surface_);
    const int stride = cairo_image_surface_get_stride(surface_);
    const auto* row = reinterpret_cast<const std::uint32_t*>(data + y * stride);
    return row[x] & 0xFFFFFF;
  }

 private:
  cairo_surface_t* surface_;
};

/** 0xRRGGBB of a colour given as 0..1 parts. */
inline std::uint32_t Packed(double r, double g, double b) {
  const auto c = [](double v) { return static_cast<std::uint32_t>(std::lround(v * 255)); };
  return c(r) << 16 | c(g) << 8 | c(b);
}

/** Whether two 0xRRGGBB colours differ by at most one step per channel (Cairo goes from 0..1
 * to 8 bits through 16, which rounds some values down). */
inline bool SameColour(std::uint32_t a, std::uint32_t b) {
  for (int shift : {0, 8, 16}) {
    const int ca = static_cast<int>(a >> shift & 0xFF), cb = static_cast<int>(b >> shift & 0xFF);
    if (std::abs(ca - cb) > 1) return false;
  }
  return true;
}

}  // namespace jig::test
