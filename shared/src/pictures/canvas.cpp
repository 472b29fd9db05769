#include "canvas.h"

#include <cairo-svg.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace jig::pictures::internal {
namespace {

bool EndsWith(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

void Check(cairo_status_t status, const std::string& path) {
  if (status != CAIRO_STATUS_SUCCESS) {
    throw std::runtime_error("cannot write " + path + ": " + cairo_status_to_string(status));
  }
}

}  // namespace

Canvas::Canvas(const std::string& path, int width, int height) : path_(path) {
  png_ = EndsWith(path, ".png");
  if (!png_ && !EndsWith(path, ".svg")) {
    throw std::invalid_argument(path + ": the picture must be .png or .svg");
  }
  // Cairo says only "error while writing to output stream"; the system's reason is clearer.
  if (std::FILE* probe = std::fopen(path.c_str(), "wb")) {
    std::fclose(probe);
  } else {
    throw std::runtime_error("cannot write " + path + ": " + std::strerror(errno));
  }
  surface_ = png_ ? cairo_image_surface_create(CAIRO_FORMAT_RGB24, width, height)
                  : cairo_svg_surface_create(path.c_str(), width, height);
  if (cairo_surface_status(surface_) != CAIRO_STATUS_SUCCESS) {
    const std::string reason = cairo_status_to_string(cairo_surface_status(surface_));
    cairo_surface_destroy(surface_);
    surface_ = nullptr;
    throw std::runtime_error("cannot write " + path + ": " + reason);
  }
  cr_ = cairo_create(surface_);
  cairo_set_source_rgb(cr_, 1, 1, 1);
  cairo_paint(cr_);
  cairo_select_font_face(cr_, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
}

Canvas::~Canvas() {
  if (cr_) cairo_destroy(cr_);
  if (surface_) cairo_surface_destroy(surface_);
}

void Canvas::Finish() {
  Check(cairo_status(cr_), path_);
  if (png_) {
    Check(cairo_surface_write_to_png(surface_, path_.c_str()), path_);
  } else {
    cairo_surface_finish(surface_);
    Check(cairo_surface_status(surface_), path_);
  }
}

void Text(cairo_t* cr, double x, double y, const std::string& text, double size) {
  cairo_set_font_size(cr, size);
  cairo_move_to(cr, x, y);
  cairo_show_text(cr, text.c_str());
}

void TextRight(cairo_t* cr, double x, double y, const std::string& text, double size) {
  cairo_set_font_size(cr, size);
  cairo_text_extents_t e;
  cairo_text_extents(cr, text.c_str(), &e);
  Text(cr, x - e.x_advance, y, text, size);
}

void TextCentred(cairo_t* cr, double x, double y, const std::string& text, double size) {
  cairo_set_font_size(cr, size);
  cairo_text_extents_t e;
  cairo_text_extents(cr, text.c_str(), &e);
  Text(cr, x - e.x_advance / 2, y, text, size);
}

}  // namespace jig::pictures::internal
