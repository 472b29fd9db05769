// A Cairo surface for one picture file: an image written as PNG, or an SVG
// document, chosen by the file's name.
#pragma once

#include <cairo.h>

#include <string>

namespace jig::pictures::internal {

class Canvas {
 public:
  /** @throws std::invalid_argument "PATH: the picture must be .png or .svg". */
  Canvas(const std::string& path, int width, int height);
  ~Canvas();
  Canvas(const Canvas&) = delete;
  Canvas& operator=(const Canvas&) = delete;

  cairo_t* cr() const { return cr_; }
  /** Writes the file. @throws std::runtime_error with Cairo's reason. */
  void Finish();

 private:
  std::string path_;
  bool png_ = false;
  cairo_surface_t* surface_ = nullptr;
  cairo_t* cr_ = nullptr;
};

/** Text at (x, y) (the baseline's left end), `size` points, in the current colour. */
void Text(cairo_t* cr, double x, double y, const std::string& text, double size = 11);
/** Text ending at x. */
void TextRight(cairo_t* cr, double x, double y, const std::string& text, double size = 11);
/** Text centred on x. */
void TextCentred(cairo_t* cr, double x, double y, const std::string& text, double size = 11);

}  // namespace jig::pictures::internal
