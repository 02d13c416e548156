// SvgCanvas: a small SVG writer for concord's plots (scenes, trajectories, error curves). World
// coordinates map into a pixel box with equal or independent axis scales; y points up.
#pragma once

#include <Eigen/Core>
#include <limits>
#include <string>
#include <vector>

#include "concord/core/result.h"

namespace concord::io {

class SvgCanvas {
 public:
  // Maps the world rectangle [min, max] into width x height pixels with a margin; with
  // `equal_aspect` both axes share one scale (maps, trajectories).
  SvgCanvas(Eigen::Vector2d world_min, Eigen::Vector2d world_max, int width, int height,
            bool equal_aspect, int margin = 40);

  void polyline(const std::vector<Eigen::Vector2d>& points, const std::string& colour,
                double stroke_width = 1.5, const std::string& extra_attributes = "");
  void circle(const Eigen::Vector2d& center, double radius_px, const std::string& colour,
              double opacity = 1.0);
  void rect(const Eigen::Vector2d& world_min, const Eigen::Vector2d& world_max,
            const std::string& colour, double opacity = 1.0);
  // Text at a pixel position (not world), e.g. titles and legends.
  void text_px(double x, double y, const std::string& text, int size = 12,
               const std::string& colour = "#222", const std::string& anchor = "start");
  void line_px(double x0, double y0, double x1, double y1, const std::string& colour,
               double stroke_width = 1.0);
  // Axes with `ticks` labelled ticks per axis and the two axis titles.
  void axes(const std::string& x_title, const std::string& y_title, int ticks = 5);
  // Opens a group carrying an id (e.g. one series); close_group() ends it.
  void open_group(const std::string& id);
  void close_group();

  Eigen::Vector2d to_px(const Eigen::Vector2d& world) const;
  std::string str() const;
  Status write(const std::string& path) const;

 private:
  Eigen::Vector2d min_, max_;
  int width_, height_, margin_;
  double sx_, sy_, ox_, oy_;
  std::string body_;
};

// The world rectangle a plot shows: grown point by point (non-finite points skipped), then
// padded so that nothing sits on the frame.
struct PlotBounds {
  Eigen::Vector2d min = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector2d max = Eigen::Vector2d::Constant(-std::numeric_limits<double>::infinity());
  void add(const Eigen::Vector2d& p) {
    if (!p.allFinite()) return;
    min = min.cwiseMin(p);
    max = max.cwiseMax(p);
  }
  bool valid() const { return (max.array() >= min.array()).all(); }
  // `fraction` of the span on every side, and a non-zero span.
  void pad(double fraction) {
    const Eigen::Vector2d span = (max - min).cwiseMax(Eigen::Vector2d(1e-6, 1e-6));
    min -= fraction * span;
    max += fraction * span;
  }
};

// A colour from a fixed, colour-blind-friendly palette (cycles).
std::string palette_colour(std::size_t index);

}  // namespace concord::io
