#pragma once
// The CPU world renderer. Everything in the world stands on the floor, so a
// vertical plane through the eye meets the world in a few grounded spans:
//
// - Side faces (front, right, left, back; their "up" is the world's up): one
//   2-D ray per face column against the walls and cones gives the hits along
//   that column, sorted by distance; rows are then filled bottom to top,
//   nearest span first, each texel written once (floor, wall, floor seen
//   over a low barrier, farther wall, ..., ceiling or sky).
// - Top and bottom faces: each texel's ray meets the ceiling (or floor)
//   plane at a point that is an affine function of the texel, and only the
//   walls within reach of that plane's footprint can cut it; those are found
//   once per frame.
// - The chair's armrests and footrest never move relative to the eye: their
//   texels are found once per eye height, then copied over each frame.
//
// - With texel spans (texel_spans.h), only the spans are drawn: a side
//   column outside its span casts no ray, rows outside it are not filled.
//
// Floor and ceiling are rasters built once from the scene (tiles, markings,
// zones, marks), so a texel costs one division and one lookup. Faces are cut
// into strips rendered in parallel (cv::parallel_for_). Deterministic: no
// state survives between frames except caches keyed by the eye height.

#include <memory>
#include <opencv2/core.hpp>
#include <vector>

#include "apps/render/scene.h"
#include "apps/render/world_renderer.h"

namespace dome::render {

class CpuRenderer final : public WorldRenderer {
 public:
  // Builds the floor and ceiling rasters (throws std::invalid_argument for a
  // face size below 8 or a scene whose rasters would exceed 64 Mtexels).
  CpuRenderer(Scene scene, RenderOptions options);
  ~CpuRenderer() override;

  const RenderOptions& options() const override { return options_; }
  const Scene& scene() const { return scene_; }
  void set_cue_arrow(const CueArrow& arrow) { options_.cue_arrow = arrow; }
  void render(const EyePose& pose, CubeFaces* faces) override;
  void set_texel_spans(TexelSpans spans) override;

  // The floor raster as built (row 0 at min.y, x to the right): for tests
  // and the operator's map.
  const cv::Mat& floor_raster() const { return floor_; }

 private:
  struct Impl;
  Scene scene_;
  RenderOptions options_;
  cv::Mat floor_, ceiling_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace dome::render
