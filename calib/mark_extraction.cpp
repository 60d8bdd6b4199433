#include "calib/mark_extraction.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <opencv2/imgproc.hpp>

#include "projection/core/error.h"

namespace dome {

void MarkExtractionOptions::validate() const {
  if (!(std::isfinite(threshold) && threshold > 0.0 && threshold <= 1.0)) {
    throw InputError("", 0, "threshold", "must lie in (0, 1] (grey level; the thesis used 1/255)");
  }
  if (!(std::isfinite(circle_margin_px) && circle_margin_px >= 0.0)) {
    throw InputError("", 0, "circle_margin_px", "must be >= 0");
  }
  if (!(std::isfinite(merge_distance_px) && merge_distance_px >= 0.0 && merge_distance_px <= 20.0)) {
    throw InputError("", 0, "merge_distance_px", "must lie in [0, 20]");
  }
  if (merge_max_area_px < 0 || min_area_px < 1) {
    throw InputError("", 0, "min_area_px", "min_area_px must be >= 1 and merge_max_area_px >= 0");
  }
  frame.validate();
}

cv::Mat grey_unit(const cv::Mat& image) {
  if (image.empty()) throw InputError("", 0, "image", "the image is empty");
  cv::Mat grey;
  if (image.channels() == 3) {
    cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  } else if (image.channels() == 4) {
    cv::cvtColor(image, grey, cv::COLOR_BGRA2GRAY);
  } else if (image.channels() == 1) {
    grey = image;
  } else {
    throw InputError("", 0, "image",
                     "need a grey or colour image, got " + std::to_string(image.channels()) + " channels");
  }
  cv::Mat out;
  switch (grey.depth()) {
    case CV_8U:
      grey.convertTo(out, CV_32F, 1.0 / 255.0);
      break;
    case CV_16U:
      grey.convertTo(out, CV_32F, 1.0 / 65535.0);
      break;
    case CV_32F:
      out = grey;
      break;
    case CV_64F:
      grey.convertTo(out, CV_32F);
      break;
    default:
      throw InputError("", 0, "image", "unsupported pixel type (need 8-bit, 16-bit or float)");
  }
  return out;
}

namespace {

int find_root(std::vector<int>& parent, int a) {
  while (parent[static_cast<size_t>(a)] != a) {
    parent[static_cast<size_t>(a)] = parent[static_cast<size_t>(parent[static_cast<size_t>(a)])];
    a = parent[static_cast<size_t>(a)];
  }
  return a;
}

// Algorithm 4.1 for one label s: the labels (other than s, among `keep`)
// within `dist` of any pixel of s, by the distance transform of "not another
// label" over s's bounding box grown by the distance.
void neighbours_within(const cv::Mat& labels, const cv::Mat& stats, const std::vector<char>& keep, int s,
                       double dist, std::vector<int>* out) {
  out->clear();
  const int grow = static_cast<int>(std::ceil(dist)) + 1;
  const int x0 = std::max(0, stats.at<int>(s, cv::CC_STAT_LEFT) - grow);
  const int y0 = std::max(0, stats.at<int>(s, cv::CC_STAT_TOP) - grow);
  const int x1 =
      std::min(labels.cols, stats.at<int>(s, cv::CC_STAT_LEFT) + stats.at<int>(s, cv::CC_STAT_WIDTH) + grow);
  const int y1 =
      std::min(labels.rows, stats.at<int>(s, cv::CC_STAT_TOP) + stats.at<int>(s, cv::CC_STAT_HEIGHT) + grow);
  const cv::Rect roi(x0, y0, x1 - x0, y1 - y0);
  const cv::Mat lab = labels(roi);
  cv::Mat not_other(roi.size(), CV_8U);
  bool any_other = false;
  for (int y = 0; y < roi.height; ++y) {
    const int* l = lab.ptr<int>(y);
    uchar* o = not_other.ptr<uchar>(y);
    for (int x = 0; x < roi.width; ++x) {
      const bool other = l[x] > 0 && l[x] != s && keep[static_cast<size_t>(l[x])];
      o[x] = other ? 0 : 255;
      any_other |= other;
    }
  }
  if (!any_other) return;
  cv::Mat d;
  cv::distanceTransform(not_other, d, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  const int r = static_cast<int>(std::floor(dist));
  const double r2 = dist * dist + 1e-9;
  for (int y = 0; y < roi.height; ++y) {
    const int* l = lab.ptr<int>(y);
    const float* dy = d.ptr<float>(y);
    for (int x = 0; x < roi.width; ++x) {
      if (l[x] != s || dy[x] > dist + 1e-6) continue;
      // This pixel of s is within reach of another label: collect them.
      for (int v = std::max(0, y - r); v <= std::min(roi.height - 1, y + r); ++v) {
        const int* lv = lab.ptr<int>(v);
        for (int u = std::max(0, x - r); u <= std::min(roi.width - 1, x + r); ++u) {
          const int t = lv[u];
          if (t <= 0 || t == s || !keep[static_cast<size_t>(t)]) continue;
          if ((u - x) * (u - x) + (v - y) * (v - y) > r2) continue;
          if (std::find(out->begin(), out->end(), t) == out->end()) out->push_back(t);
        }
      }
    }
  }
}

}  // namespace

MarkExtraction extract_marks(const cv::Mat& image, const MarkExtractionOptions& options) {
  options.validate();
  const cv::Mat grey = grey_unit(image);
  if (grey.cols != options.frame.width || grey.rows != options.frame.height) {
    throw InputError("", 0, "image",
                     "the frame is " + std::to_string(grey.cols) + " x " + std::to_string(grey.rows) +
                         " px but the frame geometry says " + std::to_string(options.frame.width) + " x " +
                         std::to_string(options.frame.height));
  }
  cv::Mat binary;
  // 1/255 in float: keep every pixel of an 8-bit frame that is not zero.
  cv::compare(grey, options.threshold - 1e-6, binary, cv::CMP_GE);
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(binary, labels, stats, centroids, 8, CV_32S);
  MarkExtraction out;
  out.labels = n - 1;

  // Which labels touch the image-circle edge: one pass over the foreground.
  const FrameGeometry& f = options.frame;
  const double edge = std::max(0.0, f.radius_px - options.circle_margin_px);
  const double edge2 = edge * edge;
  std::vector<char> touches_circle(static_cast<size_t>(n), 0);
  for (int y = 0; y < labels.rows; ++y) {
    const int* l = labels.ptr<int>(y);
    const double dy = y + 0.5 - f.centre_y_px;
    for (int x = 0; x < labels.cols; ++x) {
      if (l[x] == 0) continue;
      const double dx = x + 0.5 - f.centre_x_px;
      if (dx * dx + dy * dy >= edge2) touches_circle[static_cast<size_t>(l[x])] = 1;
    }
  }
  std::vector<char> keep(static_cast<size_t>(n), 0);
  for (int s = 1; s < n; ++s) {
    const int left = stats.at<int>(s, cv::CC_STAT_LEFT);
    const int top = stats.at<int>(s, cv::CC_STAT_TOP);
    const int right = left + stats.at<int>(s, cv::CC_STAT_WIDTH);
    const int bottom = top + stats.at<int>(s, cv::CC_STAT_HEIGHT);
    if (bottom == labels.rows) {
      ++out.dropped_bottom;
    } else if (touches_circle[static_cast<size_t>(s)]) {
      ++out.dropped_circle;
    } else if (options.drop_cut_marks && (left == 0 || top == 0 || right == labels.cols)) {
      ++out.dropped_border;
    } else {
      keep[static_cast<size_t>(s)] = 1;
    }
  }

  // Algorithm 4.1: merge pieces within the merge distance (union-find).
  std::vector<int> parent(static_cast<size_t>(n));
  std::iota(parent.begin(), parent.end(), 0);
  std::vector<int> near;
  if (options.merge_distance_px > 0.0) {
    for (int s = 1; s < n; ++s) {
      if (!keep[static_cast<size_t>(s)]) continue;
      if (options.merge_max_area_px > 0 && stats.at<int>(s, cv::CC_STAT_AREA) >= options.merge_max_area_px)
        continue;
      neighbours_within(labels, stats, keep, s, options.merge_distance_px, &near);
      for (int t : near) {
        const int a = find_root(parent, s);
        const int b = find_root(parent, t);
        if (a != b) parent[static_cast<size_t>(std::max(a, b))] = std::min(a, b);
      }
    }
  }

  // Centroids per merged mark.
  struct Acc {
    double w = 0, x = 0, y = 0;
    int area = 0, pieces = 0;
  };
  std::vector<Acc> acc(static_cast<size_t>(n));
  for (int s = 1; s < n; ++s) {
    if (keep[static_cast<size_t>(s)]) ++acc[static_cast<size_t>(find_root(parent, s))].pieces;
  }
  for (int y = 0; y < labels.rows; ++y) {
    const int* l = labels.ptr<int>(y);
    const float* g = grey.ptr<float>(y);
    for (int x = 0; x < labels.cols; ++x) {
      if (l[x] == 0 || !keep[static_cast<size_t>(l[x])]) continue;
      Acc& a = acc[static_cast<size_t>(find_root(parent, l[x]))];
      const double w = options.intensity_weighted ? g[x] : 1.0;
      a.w += w;
      a.x += w * (x + 0.5);
      a.y += w * (y + 0.5);
      ++a.area;
    }
  }
  for (int s = 1; s < n; ++s) {
    const Acc& a = acc[static_cast<size_t>(s)];
    if (a.area == 0) continue;  // not a root, or dropped
    out.merged += a.pieces - 1;
    if (a.area < options.min_area_px || a.w <= 0.0) {
      ++out.dropped_small;
      continue;
    }
    out.marks.push_back({{a.x / a.w, a.y / a.w}, a.area, a.pieces});
  }
  return out;
}

}  // namespace dome
