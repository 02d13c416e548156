#include "concord/io/svg.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>


namespace concord::io {
namespace {

std::string num(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.2f", v);
  return buffer;
}

std::string escape(const std::string& text) {
  std::string out;
  for (const char c : text) {
    switch (c) {
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '&': out += "&amp;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

}  // namespace

std::string palette_colour(std::size_t index) {
  static const char* colours[] = {"#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00",
                                  "#56B4E9", "#000000", "#F0E442", "#882255", "#44AA99",
                                  "#999933", "#AA4499", "#117733"};
  return colours[index % (sizeof(colours) / sizeof(colours[0]))];
}

SvgCanvas::SvgCanvas(Eigen::Vector2d world_min, Eigen::Vector2d world_max, int width, int height,
                     bool equal_aspect, int margin)
    : min_(world_min), max_(world_max), width_(width), height_(height), margin_(margin) {
  Eigen::Vector2d span = (max_ - min_).cwiseMax(Eigen::Vector2d(1e-9, 1e-9));
  sx_ = (width_ - 2.0 * margin_) / span.x();
  sy_ = (height_ - 2.0 * margin_) / span.y();
  if (equal_aspect) sx_ = sy_ = std::min(sx_, sy_);
  ox_ = margin_ + 0.5 * ((width_ - 2.0 * margin_) - sx_ * span.x());
  oy_ = margin_ + 0.5 * ((height_ - 2.0 * margin_) - sy_ * span.y());
}

Eigen::Vector2d SvgCanvas::to_px(const Eigen::Vector2d& w) const {
  return {ox_ + sx_ * (w.x() - min_.x()), height_ - (oy_ + sy_ * (w.y() - min_.y()))};
}

void SvgCanvas::polyline(const std::vector<Eigen::Vector2d>& points, const std::string& colour,
                         double stroke_width, const std::string& extra_attributes) {
  if (points.empty()) return;
  body_ += "<polyline fill=\"none\" stroke=\"" + colour + "\" stroke-width=\"" +
           num(stroke_width) + "\" " + extra_attributes + " points=\"";
  for (const Eigen::Vector2d& p : points) {
    const Eigen::Vector2d q = to_px(p);
    body_ += num(q.x()) + "," + num(q.y()) + " ";
  }
  body_ += "\"/>\n";
}

void SvgCanvas::circle(const Eigen::Vector2d& center, double radius_px, const std::string& colour,
                       double opacity) {
  const Eigen::Vector2d q = to_px(center);
  body_ += "<circle cx=\"" + num(q.x()) + "\" cy=\"" + num(q.y()) + "\" r=\"" + num(radius_px) +
           "\" fill=\"" + colour + "\" fill-opacity=\"" + num(opacity) + "\"/>\n";
}

void SvgCanvas::rect(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const std::string& colour,
                     double opacity) {
  const Eigen::Vector2d p = to_px(a), q = to_px(b);
  body_ += "<rect x=\"" + num(std::min(p.x(), q.x())) + "\" y=\"" + num(std::min(p.y(), q.y())) +
           "\" width=\"" + num(std::abs(q.x() - p.x())) + "\" height=\"" +
           num(std::abs(q.y() - p.y())) + "\" fill=\"" + colour + "\" fill-opacity=\"" +
           num(opacity) + "\"/>\n";
}

void SvgCanvas::text_px(double x, double y, const std::string& text, int size,
                        const std::string& colour, const std::string& anchor) {
  body_ += "<text x=\"" + num(x) + "\" y=\"" + num(y) + "\" font-family=\"sans-serif\" "
           "font-size=\"" + std::to_string(size) + "\" fill=\"" + colour + "\" text-anchor=\"" +
           anchor + "\">" + escape(text) + "</text>\n";
}

void SvgCanvas::line_px(double x0, double y0, double x1, double y1, const std::string& colour,
                        double stroke_width) {
  body_ += "<line x1=\"" + num(x0) + "\" y1=\"" + num(y0) + "\" x2=\"" + num(x1) + "\" y2=\"" +
           num(y1) + "\" stroke=\"" + colour + "\" stroke-width=\"" + num(stroke_width) + "\"/>\n";
}

void SvgCanvas::axes(const std::string& x_title, const std::string& y_title, int ticks) {
  const Eigen::Vector2d lo = to_px(min_), hi = to_px(max_);
  line_px(lo.x(), lo.y(), hi.x(), lo.y(), "#444");
  line_px(lo.x(), lo.y(), lo.x(), hi.y(), "#444");
  for (int k = 0; k <= ticks; ++k) {
    const double u = static_cast<double>(k) / ticks;
    const double wx = min_.x() + u * (max_.x() - min_.x());
    const double wy = min_.y() + u * (max_.y() - min_.y());
    const Eigen::Vector2d px = to_px({wx, min_.y()}), py = to_px({min_.x(), wy});
    line_px(px.x(), lo.y(), px.x(), lo.y() + 4, "#444");
    text_px(px.x(), lo.y() + 16, num(wx), 10, "#444", "middle");
    line_px(lo.x() - 4, py.y(), lo.x(), py.y(), "#444");
    text_px(lo.x() - 6, py.y() + 3, num(wy), 10, "#444", "end");
  }
  text_px(0.5 * (lo.x() + hi.x()), height_ - 6.0, x_title, 12, "#222", "middle");
  body_ += "<text x=\"12\" y=\"" + num(0.5 * (lo.y() + hi.y())) +
           "\" font-family=\"sans-serif\" font-size=\"12\" fill=\"#222\" text-anchor=\"middle\" "
           "transform=\"rotate(-90 12 " + num(0.5 * (lo.y() + hi.y())) + ")\">" + escape(y_title) +
           "</text>\n";
}

void SvgCanvas::open_group(const std::string& id) {
  body_ += "<g id=\"" + escape(id) + "\">\n";
}

void SvgCanvas::close_group() { body_ += "</g>\n"; }

std::string SvgCanvas::str() const {
  return "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\" "
         "width=\"" + std::to_string(width_) + "\" height=\"" + std::to_string(height_) +
         "\" viewBox=\"0 0 " + std::to_string(width_) + " " + std::to_string(height_) +
         "\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n" + body_ + "</svg>\n";
}

Status SvgCanvas::write(const std::string& path) const {
  std::ofstream file(path);
  if (!file) return io_error(path + ": cannot open for writing");
  file << str();
  if (!file) return io_error(path + ": write error");
  return ok_status();
}

}  // namespace concord::io
