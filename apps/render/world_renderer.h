#pragma once
// What every world renderer does: from the chair's eye, render the cube faces
// (SPEC §7: 90-degree pinhole images named by the direction they look in)
// of a Scene. The CPU renderer (cpu_renderer.h) is one implementation; a GPU
// one would be another, and the front end would not notice.
//
// Camera axes are the dome's (x right, y up, z back: the chair looks along
// -z); the chair's forward direction in the world is (cos heading,
// sin heading), its right (sin heading, -cos heading).

#include <array>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "apps/render/texel_spans.h"
#include "projection/cube_faces.h"

namespace dome::render {

// Where the eye is: the chair's pose on the plane and the eye height.
struct EyePose {
  double x_m = 0.0, y_m = 0.0;
  double heading_rad = 0.0;
  double eye_height_m = 1.2;  // SPEC §5 default
};

// The chair's own parts in view (thesis section 4.2.2: armrests and
// footrest at the bottom of the frame), in metres relative to the floor
// under the eye: forward is ahead of the eye, lateral to the right.
struct BodyBox {
  // Axis-aligned in the chair frame: lateral (right +), height above the
  // floor, distance ahead of the eye.
  double lateral0_m, lateral1_m, up0_m, up1_m, ahead0_m, ahead1_m;
};
struct ChairBody {
  bool visible = true;
  // When not empty, these boxes are the chair (e.g. calib/corridor.h's
  // wheelchair, so corridor frames match its generator); otherwise the
  // parametric armrests and footrest below.
  std::vector<BodyBox> boxes;
  double armrest_height_m = 0.70;  // top of the armrests above the floor
  double armrest_inner_m = 0.25;   // lateral distance of the armrests' inner edges
  double armrest_width_m = 0.06;
  double armrest_front_m = 0.20;     // armrests end this far ahead of the eye
  double armrest_back_m = 0.30;      // and start this far behind it
  double footrest_forward_m = 0.40;  // footrest's rear edge ahead of the eye
  double footrest_length_m = 0.20;
  double footrest_half_width_m = 0.20;
  double footrest_height_m = 0.12;  // top of the footrest above the floor
};

// The thesis's cue arrow (Appendix A, Listing A.2): a flat arrow in front of
// the chair at armrest height that points in a fixed world direction, like a
// compass.
struct CueArrow {
  bool visible = false;
  double world_heading_rad = 0.0;  // where it points
  double forward_m = 0.55;         // its centre ahead of the eye
  double height_m = 0.75;          // above the floor
  double length_m = 0.30;
};

struct RenderOptions {
  int face_px = 512;  // faces are face_px x face_px
  // Which faces to render (SPEC §7: any subset; the thesis used front, left,
  // right and top; the bottom face shows the floor and the chair).
  std::array<bool, dome::kFaceCount> faces{true, true, true, false, true, true};  // indexed by dome::Face
  ChairBody chair;
  CueArrow cue_arrow;
  int threads = 0;  // 0: every core (cv::parallel_for_)

  // Throws InputError naming the field: face_px in [8, 8192], threads >= 0.
  void validate() const;
};

class WorldRenderer {
 public:
  virtual ~WorldRenderer() = default;
  virtual const RenderOptions& options() const = 0;
  // Renders the chosen faces straight into the atlas of `faces` (projection/
  // cube_faces.h; CV_8UC3, face_px from the options) and marks the others
  // missing. No allocation per frame. Deterministic: the same scene, pose
  // and options give the same bytes. Throws std::invalid_argument if the
  // faces' size or type differ.
  virtual void render(const EyePose& pose, dome::CubeFaces* faces) = 0;
  // From now on draw only these texels (texels_read_by(stitcher's table));
  // the others are left as they are in the faces passed to render(). An
  // empty TexelSpans (face_px 0) draws every texel again. Throws
  // std::invalid_argument if face_px is neither 0 nor the options' face size.
  virtual void set_texel_spans(TexelSpans spans) = 0;
};

}  // namespace dome::render
