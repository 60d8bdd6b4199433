#include "calib/corridor_render.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>
#include <opencv2/core/utility.hpp>

#include "projection/core/error.h"

namespace dome {

void CorridorRenderOptions::validate() const {
  if (supersampling < 1 || supersampling > 16) {
    throw InputError("", 0, "supersampling", "must be an integer from 1 to 16");
  }
  for (double v : {mark_intensity, chair_intensity, background}) {
    if (!(std::isfinite(v) && v >= 0.0 && v <= 1.0)) {
      throw InputError("", 0, "intensity", "grey levels must lie in [0, 1]");
    }
  }
}

namespace {

// Distance along the corridor (from the near end) of mark k's centre.
double along_of(const CorridorOptions& o, int k) { return o.first_mark_m + k * o.mark_spacing_m; }

// Index of the mark slot whose along-extent contains `along`, or -1.
int slot_at(const CorridorOptions& o, int per_line, double along, double* offset) {
  const int k = static_cast<int>(std::lround((along - o.first_mark_m) / o.mark_spacing_m));
  if (k < 0 || k >= per_line) return -1;
  *offset = along - along_of(o, k);
  return std::abs(*offset) <= o.mark_size_m / 2 ? k : -1;
}

// Which line's mark covers a point on a surface: `lines` candidates with the
// in-surface distance from the line's centre for each.
int mark_on_surface(const CorridorScene& s, const Eigen::Vector3d& p, int face) {
  const CorridorOptions& o = s.options;
  const double half = o.mark_size_m / 2;
  const double hw = o.width_m / 2;
  double offset = 0.0;
  const int k = slot_at(o, s.marks_per_line, -p.z(), &offset);
  if (k < 0) return -1;
  int line = -1;
  switch (face) {
    case 0:  // floor y = 0
    case 1:  // ceiling y = H
    {
      const bool floor = face == 0;
      if (std::abs(p.x()) <= half) {
        line = static_cast<int>(floor ? MarkLine::kFloorCentre : MarkLine::kCeilingCentre);
      } else if (hw - std::abs(p.x()) <= half) {  // folded edge mark: half of it on this surface
        line = static_cast<int>(p.x() < 0 ? (floor ? MarkLine::kFloorLeft : MarkLine::kCeilingLeft)
                                          : (floor ? MarkLine::kFloorRight : MarkLine::kCeilingRight));
      }
      break;
    }
    case 2:  // left wall x = -hw
    case 3:  // right wall x = +hw
    {
      const bool left = face == 2;
      if (std::abs(p.y() - o.wall_mark_height_m) <= half) {
        line = static_cast<int>(left ? MarkLine::kWallLeft : MarkLine::kWallRight);
      } else if (p.y() <= half) {
        line = static_cast<int>(left ? MarkLine::kFloorLeft : MarkLine::kFloorRight);
      } else if (o.height_m - p.y() <= half) {
        line = static_cast<int>(left ? MarkLine::kCeilingLeft : MarkLine::kCeilingRight);
      }
      break;
    }
    default:
      return -1;  // end walls carry no marks
  }
  if (line < 0) return -1;
  const CorridorMark& m = s.marks[static_cast<size_t>(line * s.marks_per_line + k)];
  if (m.broken && std::abs(offset) <= o.broken_bar_m / 2) return -1;  // the dark bar across it
  return m.id;
}

// Nearest positive entry distance of a ray into an axis-aligned box, or inf.
double ray_box(const Eigen::Vector3d& origin, const Eigen::Vector3d& d, const CorridorBox& b) {
  double t0 = 0.0;
  double t1 = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    if (std::abs(d[a]) < 1e-300) {
      if (origin[a] < b.min_m[a] || origin[a] > b.max_m[a]) return std::numeric_limits<double>::infinity();
      continue;
    }
    double ta = (b.min_m[a] - origin[a]) / d[a];
    double tb = (b.max_m[a] - origin[a]) / d[a];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return std::numeric_limits<double>::infinity();
  }
  return t0;
}

}  // namespace

CorridorHit trace_corridor(const CorridorScene& s, const Eigen::Vector3d& view,
                           const CorridorRenderOptions& opt) {
  const CorridorOptions& o = s.options;
  const Eigen::Vector3d& c = s.camera_m;
  const double hw = o.width_m / 2;
  // Exit of the box from inside: the nearest of the three faces the ray heads for.
  double t = std::numeric_limits<double>::infinity();
  int face = -1;
  auto consider = [&](double tt, int f) {
    if (tt > 0.0 && tt < t) {
      t = tt;
      face = f;
    }
  };
  if (view.y() < 0) consider(-c.y() / view.y(), 0);
  if (view.y() > 0) consider((o.height_m - c.y()) / view.y(), 1);
  if (view.x() < 0) consider((-hw - c.x()) / view.x(), 2);
  if (view.x() > 0) consider((hw - c.x()) / view.x(), 3);
  if (view.z() < 0) consider((-o.length_m - c.z()) / view.z(), 4);
  if (view.z() > 0) consider(-c.z() / view.z(), 5);
  CorridorHit hit{opt.background, -1, false};
  for (const CorridorBox& b : s.wheelchair) {
    if (ray_box(c, view, b) < t) {
      hit.intensity = opt.chair_intensity;
      hit.chair = true;
      return hit;
    }
  }
  if (face < 0) return hit;
  const int m = mark_on_surface(s, c + t * view, face);
  if (m >= 0) {
    hit.intensity = opt.mark_intensity;
    hit.mark = m;
  }
  return hit;
}

CorridorImage render_corridor(const CorridorScene& scene, int width, int height,
                              const RayFunction& view_from_pixel, const CorridorRenderOptions& options) {
  options.validate();
  if (width <= 0 || height <= 0) throw InputError("", 0, "size", "image size must be positive");
  CorridorImage out;
  out.image = cv::Mat(height, width, CV_32F, cv::Scalar(0));
  out.chair = cv::Mat(height, width, CV_8U, cv::Scalar(0));
  const size_t n_marks = scene.marks.size();
  std::vector<double> sum_w(n_marks, 0.0), sum_x(n_marks, 0.0), sum_y(n_marks, 0.0);
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<Eigen::Vector2d> lo(n_marks, Eigen::Vector2d(inf, inf)),
      hi(n_marks, Eigen::Vector2d(-inf, -inf));
  std::mutex merge;
  const int ss = options.supersampling;
  const double w_sample = 1.0 / (ss * ss);
  cv::parallel_for_(cv::Range(0, height), [&](const cv::Range& rows) {
    std::vector<double> w(n_marks, 0.0), sx(n_marks, 0.0), sy(n_marks, 0.0);
    std::vector<Eigen::Vector2d> l(n_marks, Eigen::Vector2d(inf, inf)),
        h(n_marks, Eigen::Vector2d(-inf, -inf));
    for (int j = rows.start; j < rows.end; ++j) {
      float* row = out.image.ptr<float>(j);
      uchar* chair = out.chair.ptr<uchar>(j);
      for (int i = 0; i < width; ++i) {
        double acc = 0.0;
        for (int b = 0; b < ss; ++b) {
          for (int a = 0; a < ss; ++a) {
            const Eigen::Vector2d p(i + (a + 0.5) / ss, j + (b + 0.5) / ss);
            const auto view = view_from_pixel(p);
            if (!view) {
              acc += options.background;
              continue;
            }
            const CorridorHit hit = trace_corridor(scene, *view, options);
            acc += hit.intensity;
            if (hit.chair) chair[i] = 255;
            if (hit.mark >= 0) {
              const size_t m = static_cast<size_t>(hit.mark);
              w[m] += w_sample;
              sx[m] += w_sample * p.x();
              sy[m] += w_sample * p.y();
              l[m] = l[m].cwiseMin(p);
              h[m] = h[m].cwiseMax(p);
            }
          }
        }
        row[i] = static_cast<float>(acc * w_sample);
      }
    }
    std::lock_guard<std::mutex> lock(merge);
    for (size_t m = 0; m < n_marks; ++m) {
      sum_w[m] += w[m];
      sum_x[m] += sx[m];
      sum_y[m] += sy[m];
      lo[m] = lo[m].cwiseMin(l[m]);
      hi[m] = hi[m].cwiseMax(h[m]);
    }
  });
  for (size_t m = 0; m < n_marks; ++m) {
    if (sum_w[m] <= 0.0) continue;
    out.truth.push_back(
        {static_cast<int>(m), sum_w[m], {sum_x[m] / sum_w[m], sum_y[m] / sum_w[m]}, lo[m], hi[m]});
  }
  return out;
}

CorridorImage render_corridor_frame(const CorridorScene& scene, const ViewMap& view_map,
                                    const CorridorRenderOptions& options) {
  const FrameGeometry& f = view_map.frame();
  return render_corridor(
      scene, f.width, f.height, [&](const Eigen::Vector2d& p) { return view_map.view_from_pixel(p); },
      options);
}

std::map<Face, cv::Mat> render_corridor_cube_faces(const CorridorScene& scene, int n,
                                                   const CorridorRenderOptions& options) {
  if (n <= 0) throw InputError("", 0, "face_px", "face size must be positive");
  std::map<Face, cv::Mat> faces;
  for (const Face face : kAllFaces) {
    const CorridorImage img = render_corridor(
        scene, n, n,
        [&](const Eigen::Vector2d& p) -> std::optional<Eigen::Vector3d> {
          return direction_from_face(face, p.x(), p.y(), n);
        },
        options);
    faces[face] = to_grey8(img.image);
  }
  return faces;
}

cv::Mat to_grey8(const cv::Mat& image) {
  cv::Mat out;
  image.convertTo(out, CV_8U, 255.0);  // saturate_cast rounds to nearest and clamps
  return out;
}

}  // namespace dome
