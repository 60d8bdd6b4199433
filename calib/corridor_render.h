#pragma once
// Renders the corridor of calib/corridor.h for any set of view rays: cube
// faces (SPEC §7) for a stitcher to warp, or a dome frame directly from a
// ViewMap. Each pixel is supersampled (s x s rays) so that far marks are faint
// as in the thesis's frames (hence its threshold of 1/255, section 4.2.2).
// The renderer knows every mark's truth: the coverage-weighted centroid of
// each mark's image, from the same samples.

#include <Eigen/Core>
#include <functional>
#include <map>
#include <opencv2/core.hpp>
#include <optional>
#include <vector>

#include "calib/corridor.h"
#include "projection/cube_faces.h"
#include "projection/view_map.h"

namespace dome {

struct CorridorRenderOptions {
  int supersampling = 4;         // s: s x s rays per pixel (anti-aliasing); 1 gives a sharp, aliased image
  double mark_intensity = 1.0;   // grey level of a mark, 0..1
  double chair_intensity = 0.4;  // grey level of the wheelchair's parts
  double background = 0.0;       // walls, floor, ceiling (black in the thesis)

  void validate() const;  // throws InputError
};

// What one ray sees.
struct CorridorHit {
  double intensity = 0.0;
  int mark = -1;       // mark id, or -1
  bool chair = false;  // a wheelchair part
};

// The surface point seen along `view` (camera = dome axes, any length > 0)
// from the scene's camera.
CorridorHit trace_corridor(const CorridorScene& scene, const Eigen::Vector3d& view,
                           const CorridorRenderOptions& options);

struct MarkTruth {
  int id = -1;
  double coverage_px = 0.0;     // image area of the mark's visible, unbarred part, px^2
  Eigen::Vector2d centroid_px;  // coverage-weighted centroid (frame pixels, SPEC §2)
  Eigen::Vector2d min_px;       // bounding box of the samples that hit it
  Eigen::Vector2d max_px;
};

struct CorridorImage {
  cv::Mat image;                 // CV_32F, 0..1
  std::vector<MarkTruth> truth;  // marks with coverage > 0, by id
  cv::Mat chair;                 // CV_8U, 255 where any sample hit the wheelchair
};

// View direction (camera = dome axes) for a continuous pixel position, or
// nothing for the background.
using RayFunction = std::function<std::optional<Eigen::Vector3d>(const Eigen::Vector2d& pixel)>;

// Renders width x height pixels; runs rows in parallel (cv::parallel_for_).
CorridorImage render_corridor(const CorridorScene& scene, int width, int height,
                              const RayFunction& view_from_pixel, const CorridorRenderOptions& options = {});

// A dome frame rendered directly from a ViewMap's rays (no cube faces, no
// resampling): the cross-check of any stitcher.
CorridorImage render_corridor_frame(const CorridorScene& scene, const ViewMap& view_map,
                                    const CorridorRenderOptions& options = {});

// All six faces of SPEC §7 (projection/cube_faces.h: axes and half-texel
// convention), n x n, 8-bit grey (CV_8U), by face.
std::map<Face, cv::Mat> render_corridor_cube_faces(const CorridorScene& scene, int n,
                                                   const CorridorRenderOptions& options = {});

// 0..1 float -> 8-bit, rounded, clamped. Coverage below 1/510 rounds to 0,
// as in an 8-bit frame buffer.
cv::Mat to_grey8(const cv::Mat& image);

}  // namespace dome
