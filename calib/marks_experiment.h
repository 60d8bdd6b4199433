#pragma once
// Validation of the SPIClops sweet-spot model (SPEC §5 "Validation of §3",
// thesis section 4.2.2): extract the marks of frames stitched with different
// settings, propagate labels from frame to neighbouring frame (settings
// differing by one step in one variable) with MatchLabels, predict each
// labelled mark from the all-zero reference frame with F (SPEC §3) and compare
// with where it was measured.
//
// Two entry points:
//   validate_marks  — any set of frames with known settings (a lab's own
//                     stitcher: `dome marks validate`);
//   run_marks_experiment — the thesis's experiment end to end: render the
//                     corridor's cube faces once, stitch the frames of two
//                     one-at-a-time sweeps with our stitcher, validate, and
//                     score the labels against the renderer's truth.

#include <Eigen/Core>
#include <functional>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "calib/corridor.h"
#include "calib/corridor_render.h"
#include "calib/label_matching.h"
#include "calib/mark_extraction.h"
#include "projection/frame_geometry.h"
#include "projection/sweet_spot.h"

namespace dome {

struct MarksFrame {
  std::string name;  // file name or a description, for messages and outputs
  SweetSpotSettings settings;
  cv::Mat image;  // any type extract_marks reads
};

struct MarksValidationOptions {
  MarkExtractionOptions extraction;
  LabelMatchOptions matching;
  double step = 0.1;                 // settings step that makes two frames neighbours (one variable only)
  double step_tolerance = 1e-6;      // a variable moved by `step` (or on one sweep line) within this
  double settings_tolerance = 1e-9;  // two settings are the same when no variable differs by more
  // Bridge between sets of frames not joined by neighbour steps (SPEC §5):
  // from a frame with `bridge_from` settings (unlabelled set) to one with
  // `bridge_to` (labelled set). If either is missing, the closest pair of
  // settings across the two sets is used.
  SweetSpotSettings bridge_from{0.43, -0.28, 0.0, -0.30};
  SweetSpotSettings bridge_to{0.4, 0.0, 0.0, 0.0};
  // The bridge is matched from the model's prediction (F, SPEC §3) of where
  // the marks of one frame were in the other: the two frames differ too much
  // for a registration. A neighbour match that labels fewer than this
  // fraction of the smaller frame's marks is retried the same way (and the
  // frame is flagged `model_assisted`).
  double min_explained = 0.8;
  // A neighbour match of fewer marks than this cannot be checked by any
  // registration (a homography needs 4) and is redone from F the same way.
  int min_checked_matches = 4;
  // Tracks along a sweep (calib/mark_tracks.h): a mark new to the line
  // moves with the median step of this many nearest tracked marks (odd).
  int track_neighbours = 3;
  // The match from the tracks replaces the plain one when it matches as
  // many, or when the plain match's marks lie more than track_disagreement
  // times as far from the tracks as its own (median px) while it matches at
  // least track_matched_numerator / track_matched_denominator as many.
  double track_disagreement = 2.0;
  int track_matched_numerator = 9;
  int track_matched_denominator = 10;

  void validate() const;  // throws InputError
};

struct MarkPosition {
  int frame = 0;              // index into the frames
  int label = 0;              // label propagated from the start frame
  Eigen::Vector2d measured;   // centroid in this frame
  Eigen::Vector2d predicted;  // F(centroid in the all-zero frame; settings)
  int truth = -1;             // the renderer's mark id, when known
  bool correct = false;       // truth equals the label's truth in the all-zero frame
};

struct MarksFrameSummary {
  std::string name;
  SweetSpotSettings settings;
  int marks = 0;                // extracted
  int positions = 0;            // labelled and predictable
  int unmatched = 0;            // marks left without a label by the matching
  int parent = -1;              // frame it was matched against (-1: the start frame)
  bool model_assisted = false;  // matched from F's prediction (the bridge, or a failed registration)
};

struct RegressionFit {
  double slope = 0, intercept = 0, r2 = 0;  // measured = slope * predicted + intercept
};

struct MarksValidation {
  std::vector<MarksFrameSummary> frames;
  std::vector<MarkPosition> positions;
  int start_frame = -1;      // frame with the most marks where labelling began
  int reference_frame = -1;  // the all-zero frame
  RegressionFit fit_x, fit_y;
  double mean_px = 0, sd_px = 0, median_px = 0, p95_px = 0, max_px = 0;
  double labelled_correct = -1;  // fraction of positions with the true label; -1 without truth
  int positions_possible = -1;   // with truth: extracted marks (all frames) whose mark was also extracted in
                                 // the reference frame, the most positions any matching could give
};

// Truth for scoring the labels: the mark id seen at `pixel` of the frame with
// `settings`, or -1.
using MarkTruthFunction = std::function<int(const SweetSpotSettings& settings, const Eigen::Vector2d& pixel)>;

// In steps: check the frames, extract their marks, propagate the labels
// (calib/label_propagation.h), predict each labelled mark from the
// reference frame with F and score it, and the statistics. Throws
// InputError (naming the frame) for an empty frame, frames of different
// sizes or not the frame geometry's size, no all-zero reference frame, or
// duplicate settings.
MarksValidation validate_marks(const std::vector<MarksFrame>& frames, const MarksValidationOptions& options,
                               const MarkTruthFunction& truth = nullptr);

// The settings of SPEC §5: each variable swept by +-steps*step around each
// start, one at a time; settings outside the model's domain (|E| >= 1 or
// |L| >= 1, e.g. LZ = -1.1 around LZ = -0.6) are left out and listed in
// `skipped`.
std::vector<SweetSpotSettings> sweep_settings(const std::vector<SweetSpotSettings>& starts, double step,
                                              int steps, std::vector<SweetSpotSettings>* skipped = nullptr);

struct MarksExperimentOptions {
  CorridorOptions corridor;
  CorridorRenderOptions render;  // supersampling of the cube faces
  int face_px = 512;             // cube-face size, texels (1..8192)
  std::vector<SweetSpotSettings> starts = {{0, 0, 0, 0}, {0.43, -0.28, 0, -0.6}};  // SPEC §5
  int steps = 5;             // +-0.5 in steps of 0.1 (1..20)
  bool direct = false;       // render frames straight from the rays instead of stitching faces
  bool keep_frames = false;  // return the frames (for saving)
  // Extraction, matching and the sweep's step. Its extraction.frame is the
  // geometry the frames are stitched with, the one frame of the experiment.
  MarksValidationOptions validation;

  void validate() const;  // throws InputError
};

struct MarksExperiment {
  MarksValidation validation;
  std::vector<SweetSpotSettings> skipped;
  std::vector<MarksFrame> frames;  // with keep_frames
  double render_seconds = 0, stitch_seconds = 0, validate_seconds = 0;
};

MarksExperiment run_marks_experiment(const MarksExperimentOptions& options);

// The renderer's truth for stitched frames: the id of the mark that the ray
// the stitcher samples at `pixel` hits, or the nearest such within `max_px`,
// else -1. Independent of F's forward map and of the matching. `scene` must
// outlive the function.
MarkTruthFunction corridor_truth(const CorridorScene& scene, const FrameGeometry& frame, double max_px = 3.0);

// Least-squares line and R^2 of measured against predicted.
RegressionFit fit_line(const std::vector<double>& predicted, const std::vector<double>& measured);

}  // namespace dome
