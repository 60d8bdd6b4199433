#include "calib/marks_experiment.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>
#include <set>

#include "calib/label_propagation.h"
#include "projection/core/error.h"
#include "projection/core/statistics.h"
#include "projection/cube_faces.h"
#include "projection/ideal_lens.h"
#include "projection/stitcher.h"
#include "projection/view_map.h"
#include "projection/warp_table.h"

namespace dome {

void MarksValidationOptions::validate() const {
  extraction.validate();
  matching.validate();
  if (!(std::isfinite(step) && step > 0.0)) throw InputError("", 0, "step", "must be a positive number");
  if (!(step_tolerance > 0.0 && step_tolerance < 0.5 * step)) {
    throw InputError("", 0, "step_tolerance",
                     "must lie in (0, step / 2): no step may pass for none or for two");
  }
  if (!(settings_tolerance > 0.0 && settings_tolerance <= step_tolerance)) {
    throw InputError("", 0, "settings_tolerance", "must lie in (0, step_tolerance]");
  }
  bridge_from.validate("", "bridge_from");
  bridge_to.validate("", "bridge_to");
  if (!(min_explained >= 0.0 && min_explained <= 1.0))
    throw InputError("", 0, "min_explained", "must lie in [0, 1]");
  if (min_checked_matches < 0) throw InputError("", 0, "min_checked_matches", "must be >= 0");
  if (track_neighbours < 1 || track_neighbours % 2 == 0) {
    throw InputError("", 0, "track_neighbours",
                     "must be odd and positive (the median is one of their steps)");
  }
  if (!(std::isfinite(track_disagreement) && track_disagreement >= 1.0)) {
    throw InputError("", 0, "track_disagreement", "must be a number >= 1");
  }
  if (track_matched_denominator < 1) throw InputError("", 0, "track_matched_denominator", "must be >= 1");
  if (track_matched_numerator < 0 || track_matched_numerator > track_matched_denominator) {
    throw InputError("", 0, "track_matched_numerator", "must lie in [0, track_matched_denominator]");
  }
}

void MarksExperimentOptions::validate() const {
  corridor.validate();
  render.validate();
  if (face_px < 1 || face_px > 8192)
    throw InputError("", 0, "face_px", "must be from 1 to 8192 (as CubeFaces)");
  for (const SweetSpotSettings& s : starts) s.validate("", "starts");
  if (steps < 1 || steps > 20) throw InputError("", 0, "steps", "must be from 1 to 20");
  validation.validate();  // with the frame geometry, validation.extraction.frame
}

namespace {

// The sweep's settings lie on a grid of 1e-9 and are told apart on it.
constexpr double kGridPerUnit = 1e9;

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

RegressionFit fit_line(const std::vector<double>& x, const std::vector<double>& y) {
  RegressionFit f;
  const size_t n = std::min(x.size(), y.size());
  if (n < 2) return f;
  double mx = 0, my = 0;
  for (size_t i = 0; i < n; ++i) mx += x[i], my += y[i];
  mx /= static_cast<double>(n);
  my /= static_cast<double>(n);
  double sxx = 0, sxy = 0, syy = 0;
  for (size_t i = 0; i < n; ++i) {
    sxx += (x[i] - mx) * (x[i] - mx);
    sxy += (x[i] - mx) * (y[i] - my);
    syy += (y[i] - my) * (y[i] - my);
  }
  if (sxx <= 0.0 || syy <= 0.0) return f;
  f.slope = sxy / sxx;
  f.intercept = my - f.slope * mx;
  double ss_res = 0;
  for (size_t i = 0; i < n; ++i) {
    const double r = y[i] - (f.slope * x[i] + f.intercept);
    ss_res += r * r;
  }
  f.r2 = 1.0 - ss_res / syy;
  return f;
}

std::vector<SweetSpotSettings> sweep_settings(const std::vector<SweetSpotSettings>& starts, double step,
                                              int steps, std::vector<SweetSpotSettings>* skipped) {
  std::vector<SweetSpotSettings> out;
  auto add = [&](const SweetSpotSettings& s) {
    for (const auto& o : out) {
      if (same_settings(o, s, 1.0 / kGridPerUnit)) return;
    }
    if (s.eye().norm() >= 1.0 || s.lens().norm() >= 1.0) {
      if (skipped) skipped->push_back(s);
      return;
    }
    out.push_back(s);
  };
  for (const SweetSpotSettings& start : starts) {
    add(start);
    for (int v = 0; v < 4; ++v) {
      for (int k = -steps; k <= steps; ++k) {
        if (k == 0) continue;
        Eigen::Vector4d x = settings_vector(start);
        // Round to the step grid so that 0.43 + 0.1 k prints and compares cleanly.
        x[v] = std::round((x[v] + k * step) * kGridPerUnit) / kGridPerUnit;
        add({x[0], x[1], x[2], x[3]});
      }
    }
  }
  return out;
}

namespace {

// ---- validate_marks, step 1: the frames can be compared -------------------

void check_image(const MarksFrame& f, const MarksFrame& first, const FrameGeometry& geom) {
  if (f.image.empty()) throw InputError(f.name, 0, "image", "the frame is empty (no pixels)");
  if (f.image.cols != first.image.cols || f.image.rows != first.image.rows) {
    throw InputError(f.name, 0, "image",
                     "frames differ in size: " + std::to_string(f.image.cols) + " x " +
                         std::to_string(f.image.rows) + " here, " + std::to_string(first.image.cols) + " x " +
                         std::to_string(first.image.rows) + " in " + first.name);
  }
  if (f.image.cols != geom.width || f.image.rows != geom.height) {
    throw InputError(f.name, 0, "image",
                     "the frame is " + std::to_string(f.image.cols) + " x " + std::to_string(f.image.rows) +
                         " px but the frame geometry is " + std::to_string(geom.width) + " x " +
                         std::to_string(geom.height) + " (set --width/--height)");
  }
  f.settings.validate(f.name, "settings");
}

// Checks every frame; returns the reference frame (settings 0,0,0,0).
int check_frames(const std::vector<MarksFrame>& frames, const MarksValidationOptions& options) {
  if (frames.empty()) throw InputError("", 0, "frames", "no frames to validate");
  for (const MarksFrame& f : frames) check_image(f, frames[0], options.extraction.frame);
  int reference = -1;
  for (size_t i = 0; i < frames.size(); ++i) {
    for (size_t j = 0; j < i; ++j) {
      if (same_settings(frames[i].settings, frames[j].settings, options.settings_tolerance))
        throw InputError(frames[i].name, 0, "settings", "same settings as " + frames[j].name);
    }
    if (same_settings(frames[i].settings, SweetSpotSettings{}, options.settings_tolerance))
      reference = static_cast<int>(i);
  }
  if (reference < 0) {
    throw InputError("", 0, "settings", "no reference frame: one frame must have settings 0,0,0,0 (SPEC §3)");
  }
  return reference;
}

// ---- step 2: extraction ---------------------------------------------------

// Each frame's mark centroids (frames in parallel), extracted once: every
// match reads them.
std::vector<std::vector<Eigen::Vector2d>> extract_centroids(const std::vector<MarksFrame>& frames,
                                                            const MarkExtractionOptions& options) {
  std::vector<std::vector<Eigen::Vector2d>> out(frames.size());
  cv::parallel_for_(cv::Range(0, static_cast<int>(frames.size())), [&](const cv::Range& r) {
    for (size_t i = static_cast<size_t>(r.start); i < static_cast<size_t>(r.end); ++i) {
      for (const ExtractedMark& m : extract_marks(frames[i].image, options).marks)
        out[i].push_back(m.centroid_px);
    }
  });
  return out;
}

std::vector<SweetSpotSettings> settings_of(const std::vector<MarksFrame>& frames) {
  std::vector<SweetSpotSettings> out;
  for (const MarksFrame& f : frames) out.push_back(f.settings);
  return out;
}

// ---- step 4: prediction with F from the all-zero frame, and the scores ----

// The reference frame's marks by label, and with truth which mark each is.
struct ReferenceMarks {
  std::map<int, Eigen::Vector2d> position;
  std::map<int, int> truth;
  std::set<int> ids;  // the true marks extracted in the reference frame
};

ReferenceMarks reference_marks(const std::vector<Eigen::Vector2d>& centroids, const FrameLabels& labels,
                               const MarkTruthFunction& truth) {
  ReferenceMarks ref;
  for (size_t j = 0; j < labels.labels.size(); ++j) {
    ref.position[labels.labels[j]] = centroids[j];
    if (truth) ref.truth[labels.labels[j]] = truth(SweetSpotSettings{}, centroids[j]);
  }
  for (const auto& [label, t] : ref.truth) {
    if (t >= 0) ref.ids.insert(t);
  }
  return ref;
}

// One frame's positions: each mark whose label the reference frame has,
// predicted with F from its centroid there.
std::vector<MarkPosition> frame_positions(int frame, const MarksFrame& f,
                                          const std::vector<Eigen::Vector2d>& centroids,
                                          const FrameLabels& labels, const ReferenceMarks& ref,
                                          const FrameGeometry& geom, const MarkTruthFunction& truth) {
  const SweetSpotMap map(geom, f.settings);
  std::vector<MarkPosition> out;
  for (size_t j = 0; j < labels.labels.size(); ++j) {
    const int label = labels.labels[j];
    const auto it = ref.position.find(label);
    if (it == ref.position.end()) continue;
    MarkPosition p;
    p.frame = frame;
    p.label = label;
    p.measured = centroids[j];
    p.predicted = map.frame_from_reference(it->second).pixel;
    if (truth) {
      p.truth = truth(f.settings, p.measured);
      p.correct = p.truth >= 0 && p.truth == ref.truth.at(label);
    }
    out.push_back(p);
  }
  return out;
}

// The most positions this frame could give: its extracted marks whose true
// mark was also extracted in the reference frame.
int possible_positions(const MarksFrame& f, const std::vector<Eigen::Vector2d>& centroids,
                       const ReferenceMarks& ref, const MarkTruthFunction& truth) {
  int possible = 0;
  for (const Eigen::Vector2d& c : centroids) {
    const int t = truth(f.settings, c);
    if (t >= 0 && ref.ids.count(t)) ++possible;
  }
  return possible;
}

// Fills out's frames and positions; returns the positions possible (0
// without truth).
int predict_and_score(const std::vector<MarksFrame>& frames,
                      const std::vector<std::vector<Eigen::Vector2d>>& marks,
                      const std::vector<FrameLabels>& labels, const FrameGeometry& geom,
                      const MarkTruthFunction& truth, MarksValidation* out) {
  const size_t ref = static_cast<size_t>(out->reference_frame);
  const ReferenceMarks reference = reference_marks(marks[ref], labels[ref], truth);
  int possible = 0;
  for (size_t i = 0; i < frames.size(); ++i) {
    const std::vector<MarkPosition> positions =
        frame_positions(static_cast<int>(i), frames[i], marks[i], labels[i], reference, geom, truth);
    MarksFrameSummary s;
    s.name = frames[i].name;
    s.settings = frames[i].settings;
    s.marks = static_cast<int>(marks[i].size());
    s.positions = static_cast<int>(positions.size());
    s.unmatched = labels[i].unmatched;
    s.parent = labels[i].parent;
    s.model_assisted = labels[i].model_assisted;
    out->frames.push_back(s);
    out->positions.insert(out->positions.end(), positions.begin(), positions.end());
    if (truth) possible += possible_positions(frames[i], marks[i], reference, truth);
  }
  return possible;
}

// ---- step 5: the statistics of measured against predicted -----------------

void add_statistics(bool scored, int possible, MarksValidation* out) {
  if (out->positions.empty()) return;
  std::vector<double> px, py, mx, my, dist;
  int correct = 0;
  for (const MarkPosition& p : out->positions) {
    px.push_back(p.predicted.x());
    py.push_back(p.predicted.y());
    mx.push_back(p.measured.x());
    my.push_back(p.measured.y());
    dist.push_back((p.measured - p.predicted).norm());
    correct += p.correct;
  }
  out->fit_x = fit_line(px, mx);
  out->fit_y = fit_line(py, my);
  double sum = 0, sum2 = 0;
  for (double d : dist) sum += d, sum2 += d * d;
  const double m = sum / static_cast<double>(dist.size());
  out->mean_px = m;
  out->sd_px = dist.size() > 1
                   ? std::sqrt(std::max(0.0, (sum2 - sum * m) / static_cast<double>(dist.size() - 1)))
                   : 0.0;
  out->median_px = quantile(dist, 0.5, QuantileMethod::kLinear);
  out->p95_px = quantile(dist, 0.95, QuantileMethod::kLinear);
  out->max_px = *std::max_element(dist.begin(), dist.end());
  if (scored) out->labelled_correct = static_cast<double>(correct) / static_cast<double>(dist.size());
  if (scored) out->positions_possible = possible;
}

}  // namespace

MarksValidation validate_marks(const std::vector<MarksFrame>& frames, const MarksValidationOptions& options,
                               const MarkTruthFunction& truth) {
  options.validate();
  MarksValidation out;
  out.reference_frame = check_frames(frames, options);
  const std::vector<std::vector<Eigen::Vector2d>> marks = extract_centroids(frames, options.extraction);
  // Step 3: labels spread over neighbour steps from the reference's set,
  // the other sets joined by bridges (calib/label_propagation.h).
  LabelPropagation propagation(settings_of(frames), marks, options);
  out.start_frame = propagation.propagate_from(out.reference_frame);
  const int possible =
      predict_and_score(frames, marks, propagation.frames(), options.extraction.frame, truth, &out);
  add_statistics(truth != nullptr, possible, &out);
  return out;
}

MarkTruthFunction corridor_truth(const CorridorScene& scene, const FrameGeometry& frame, double max_px) {
  // What the frame shows at the pixel: the ray the stitcher samples there
  // (SPEC §3 inverse map), traced through the corridor. A mark's centroid
  // lies on its footprint unless a bar crosses it there or the footprint is
  // bent, so the nearest hit within max_px (rings of half a pixel) counts.
  const CorridorRenderOptions ro;
  return [&scene, frame, max_px, ro](const SweetSpotSettings& s, const Eigen::Vector2d& pixel) {
    const SweetSpotMap map(frame, s);
    auto hit = [&](const Eigen::Vector2d& p) {
      return trace_corridor(scene, map.view_from_frame(p), ro).mark;
    };
    int m = hit(pixel);
    if (m >= 0) return m;
    for (double r = 0.5; r <= max_px + 1e-9; r += 0.5) {
      const int n = std::max(8, static_cast<int>(std::ceil(2.0 * kPi * r / 0.5)));
      for (int k = 0; k < n; ++k) {
        const double a = 2.0 * kPi * k / n;
        m = hit(pixel + r * Eigen::Vector2d(std::cos(a), std::sin(a)));
        if (m >= 0) return m;
      }
    }
    return -1;
  };
}

namespace {

// ---- run_marks_experiment: render, stitch, validate -----------------------

std::vector<MarksFrame> unrendered_frames(const std::vector<SweetSpotSettings>& settings) {
  std::vector<MarksFrame> frames(settings.size());
  for (size_t i = 0; i < settings.size(); ++i)
    frames[i].settings = settings[i], frames[i].name = settings[i].to_string();
  return frames;
}

// --direct: each frame rendered straight from its rays (frames in parallel).
void render_frames(const CorridorScene& scene, const MarksExperimentOptions& o,
                   std::vector<MarksFrame>* frames) {
  cv::parallel_for_(cv::Range(0, static_cast<int>(frames->size())), [&](const cv::Range& r) {
    for (size_t i = static_cast<size_t>(r.start); i < static_cast<size_t>(r.end); ++i) {
      MarksFrame& f = (*frames)[i];
      const SweetSpotViewMap vm(o.validation.extraction.frame, f.settings);
      f.image = to_grey8(render_corridor_frame(scene, vm, o.render).image);
    }
  });
}

// The corridor's six faces, rendered once, with the rings the stitcher samples.
CubeFaces render_faces(const CorridorScene& scene, const MarksExperimentOptions& o) {
  const std::map<Face, cv::Mat> grey = render_corridor_cube_faces(scene, o.face_px, o.render);
  CubeFaces faces(o.face_px, CV_8UC3);
  for (Face f : kAllFaces) faces.set(f, grey.at(f));
  const StitchOptions so;
  const SweetSpotViewMap reference(o.validation.extraction.frame, {});
  faces.refresh_borders(Stitcher(WarpTable::build(reference, o.face_px, 1), so).background_for(faces.type()));
  return faces;
}

// Each frame stitched from the faces with our stitcher (frames in parallel,
// one thread each).
void stitch_frames(const CubeFaces& faces, const MarksExperimentOptions& o, std::vector<MarksFrame>* frames) {
  cv::parallel_for_(cv::Range(0, static_cast<int>(frames->size())), [&](const cv::Range& r) {
    StitchOptions one;
    one.threads = 1;
    for (size_t i = static_cast<size_t>(r.start); i < static_cast<size_t>(r.end); ++i) {
      MarksFrame& f = (*frames)[i];
      const SweetSpotViewMap vm(o.validation.extraction.frame, f.settings);
      const Stitcher stitcher(WarpTable::build(vm, o.face_px, 1), one);
      cv::Mat colour;
      stitcher.remap_only(faces, colour);
      cv::cvtColor(colour, f.image, cv::COLOR_BGR2GRAY);
    }
  });
}

}  // namespace

MarksExperiment run_marks_experiment(const MarksExperimentOptions& o) {
  o.validate();
  MarksExperiment out;
  const CorridorScene scene = make_corridor_scene(o.corridor);
  std::vector<MarksFrame> frames =
      unrendered_frames(sweep_settings(o.starts, o.validation.step, o.steps, &out.skipped));
  auto t0 = std::chrono::steady_clock::now();
  if (o.direct) {
    render_frames(scene, o, &frames);
    out.render_seconds = seconds_since(t0);
  } else {
    const CubeFaces faces = render_faces(scene, o);
    out.render_seconds = seconds_since(t0);
    t0 = std::chrono::steady_clock::now();
    stitch_frames(faces, o, &frames);
    out.stitch_seconds = seconds_since(t0);
  }
  t0 = std::chrono::steady_clock::now();
  out.validation = validate_marks(frames, o.validation, corridor_truth(scene, o.validation.extraction.frame));
  out.validate_seconds = seconds_since(t0);
  if (o.keep_frames) out.frames = std::move(frames);
  return out;
}

}  // namespace dome
