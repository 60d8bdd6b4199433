#include "calib/grid_frames.h"

#include <cmath>
#include <stdexcept>

#include "projection/core/error.h"

namespace dome {

void GridOptions::validate() const {
  if (spacing_px < 4) throw InputError("", 0, "spacing_px", "grid spacing must be at least 4 px");
  if (line_width_px < 1) throw InputError("", 0, "line_width_px", "must be at least 1 px");
  if (!(max_rho > 0 && max_rho <= 1)) throw InputError("", 0, "max_rho", "must lie in (0, 1]");
}

namespace {

// Line coordinates c + offset + k * spacing within [0, extent].
std::vector<double> line_positions(double centre, double offset, int spacing, int extent) {
  std::vector<double> out;
  const double first = centre + offset - spacing * std::floor((centre + offset) / spacing);
  for (double x = first; x <= extent; x += spacing) out.push_back(x);
  return out;
}

void check(int which, const GridOptions& o) {
  if (which != 0 && which != 1) throw std::invalid_argument("grid: which must be 0 or 1");
  if (o.spacing_px < 4) throw std::invalid_argument("grid: spacing must be at least 4 px");
}

}  // namespace

std::vector<Eigen::Vector2d> grid_intersections(const FrameGeometry& frame, int which, const GridOptions& o) {
  check(which, o);
  const double off = which == 0 ? 0.0 : 0.5 * o.spacing_px;
  const auto xs = line_positions(frame.centre_x_px, off, o.spacing_px, frame.width);
  const auto ys = line_positions(frame.centre_y_px, off, o.spacing_px, frame.height);
  std::vector<Eigen::Vector2d> points;
  for (double y : ys) {
    for (double x : xs) {
      const Eigen::Vector2d p(x, y);
      if (!frame.in_frame(p) || x >= frame.width || y >= frame.height) continue;
      if (frame.normalised_from_pixel(p).norm() > o.max_rho) continue;
      points.push_back(p);
    }
  }
  return points;
}

cv::Mat grid_frame(const FrameGeometry& frame, int which, const GridOptions& o) {
  check(which, o);
  const double off = which == 0 ? 0.0 : 0.5 * o.spacing_px;
  cv::Mat img(frame.height, frame.width, CV_8UC3, cv::Scalar(0, 0, 0));
  const double half = 0.5 * o.line_width_px;
  const auto xs = line_positions(frame.centre_x_px, off, o.spacing_px, frame.width);
  const auto ys = line_positions(frame.centre_y_px, off, o.spacing_px, frame.height);
  for (int j = 0; j < frame.height; ++j) {
    auto* row = img.ptr<cv::Vec3b>(j);
    const double yc = j + 0.5;
    bool on_row = false;
    for (double y : ys) on_row = on_row || std::fabs(yc - y) <= half;
    for (int i = 0; i < frame.width; ++i) {
      const double xc = i + 0.5;
      if (!frame.in_circle({xc, yc})) continue;
      bool on = on_row;
      for (size_t k = 0; !on && k < xs.size(); ++k) on = std::fabs(xc - xs[k]) <= half;
      if (on) row[i] = cv::Vec3b(0, 255, 0);
    }
  }
  return img;
}

std::string grid_intersections_csv(const std::vector<Eigen::Vector2d>& points) {
  std::string s = "x_px,y_px\n";
  for (const auto& p : points) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.10g,%.10g\n", p.x(), p.y());
    s += buf;
  }
  return s;
}

}  // namespace dome
