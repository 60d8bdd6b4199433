#pragma once
// The warp in the formats other dome software reads (SPEC §7 "Export").
//
// Paul Bourke warp mesh (text; read by his warpplayer, Celestia, Unity and
// Blender dome plugins):
//   2                      mesh type: rectangular grid
//   nx ny                  nodes per row, rows
//   x y u v i              nx * ny lines, rows from the bottom of the frame
//   ...                    to the top, left to right within a row
// x in [-w/h, w/h] and y in [-1, 1] (up) place the node on the projector
// frame; u, v in [0, 1] (v up) are its texture coordinates in a square
// 180-degree equidistant fisheye of the viewer's view (forward -z: the
// reference frame of SPEC §3, seen from the eye); i in [0, 1] is the
// brightness, 0 for nodes that show nothing (outside the image circle or
// the frame, or looking more than 90 degrees off forward, which a fisheye
// texture cannot hold). A node sits at continuous pixel coordinates
// (k step, l step), the last column and row on the frame's edge.
//
// Dense float maps (.npy, NumPy's format): height x width x 2 float32, the
// reference-frame pixel (x_px, y_px; SPEC §2) each output pixel centre shows,
// NaN where it shows nothing. For SPIClops mode this is `dome project
// --inverse` at every pixel.
//
// To add a format: a writer from a ViewMap beside these, and a reader that
// gives back a ViewMap, so that a round-trip test can stitch through it.

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "projection/frame_geometry.h"
#include "projection/view_map.h"

namespace dome {

struct WarpMeshNode {
  double x = 0, y = 0;  // frame position, normalised device coordinates
  double u = 0, v = 0;  // fisheye texture coordinates
  double i = 0;         // brightness; 0 = unused node
};

struct WarpMesh {
  int nx = 0, ny = 0;
  std::vector<WarpMeshNode> nodes;  // ny rows of nx, bottom row first
  const WarpMeshNode& at(int column, int row) const { return nodes[static_cast<size_t>(row) * nx + column]; }
};

// Samples `map` on a grid of nodes `step_px` apart (step >= 1).
WarpMesh make_warp_mesh(const ViewMap& map, int step_px);
// The mesh file's text (Paul Bourke's format, type 2), and that text written
// atomically to `path`.
std::string warp_mesh_text(const WarpMesh& mesh);
void write_warp_mesh(const std::string& path, const WarpMesh& mesh);
// Throws InputError naming file, line and field for a malformed mesh.
WarpMesh read_warp_mesh(const std::string& path);

// A ViewMap read from a warp mesh: bilinear interpolation of (u, v) between
// the four nodes around a pixel (nothing if any of them is unused). Throws
// InputError if the mesh is not a rectangular grid whose aspect matches the
// frame's.
class WarpMeshViewMap final : public ViewMap {
 public:
  WarpMeshViewMap(const FrameGeometry& frame, WarpMesh mesh, const std::string& file = "");
  const FrameGeometry& frame() const override { return frame_; }
  std::optional<Eigen::Vector3d> view_from_pixel(const Eigen::Vector2d& pixel) const override;

 private:
  FrameGeometry frame_;
  WarpMesh mesh_;
  std::vector<double> column_px_, row_px_;  // node positions in pixels; rows from the top
};

// Reference-frame pixel per output pixel (CV_32FC2, NaN for nothing).
cv::Mat float_maps(const ViewMap& map);
// The maps as the bytes of a .npy file (version 1.0, '<f4', C order), and
// those bytes written atomically to `path`.
std::string float_maps_npy(const ViewMap& map);
void write_float_maps(const std::string& path, const ViewMap& map);
// Reads a .npy written by write_float_maps (float32, H x W x 2).
cv::Mat read_float_maps(const std::string& path);

}  // namespace dome
