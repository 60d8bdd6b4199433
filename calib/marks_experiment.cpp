#include "calib/marks_experiment.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <limits>
#include <map>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>
#include <set>

#include "calib/mark_tracks.h"
#include "projection/cube_faces.h"
#include "projection/core/error.h"
#include "projection/core/statistics.h"
#include "projection/ideal_lens.h"
#include "projection/stitcher.h"
#include "projection/view_map.h"
#include "projection/warp_table.h"

namespace dome {

void MarksValidationOptions::validate() const {
  extraction.validate();
  matching.validate();
  if (!(std::isfinite(step) && step > 0.0)) throw InputError("", 0, "step", "must be a positive number");
  if (!(min_explained >= 0.0 && min_explained <= 1.0))
    throw InputError("", 0, "min_explained", "must lie in [0, 1]");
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

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

Eigen::Vector4d vec(const SweetSpotSettings& s) { return {s.ey, s.ez, s.ly, s.lz}; }

bool same(const SweetSpotSettings& a, const SweetSpotSettings& b) {
  return (vec(a) - vec(b)).cwiseAbs().maxCoeff() < 1e-9;
}

bool neighbours(const SweetSpotSettings& a, const SweetSpotSettings& b, double step) {
  const Eigen::Vector4d d = (vec(a) - vec(b)).cwiseAbs();
  int moved = 0;
  for (int i = 0; i < 4; ++i) {
    if (std::abs(d[i] - step) < 1e-6) {
      ++moved;
    } else if (d[i] > 1e-9) {
      return false;
    }
  }
  return moved == 1;
}

// Median distance between the marks of `other` and the `templ` positions
// they are matched to (infinity when nothing is matched).
double median_distance_to(const std::vector<Eigen::Vector2d>& templ,
                          const std::vector<Eigen::Vector2d>& other, const LabelMatch& match) {
  std::vector<double> d;
  for (size_t j = 0; j < other.size(); ++j) {
    if (match.template_of[j] >= 0)
      d.push_back((templ[static_cast<size_t>(match.template_of[j])] - other[j]).norm());
  }
  return d.empty() ? std::numeric_limits<double>::infinity() : median(d);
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
      if (same(o, s)) return;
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
        Eigen::Vector4d x = vec(start);
        // Round to the step grid so that 0.43 + 0.1 k prints and compares cleanly.
        x[v] = std::round((x[v] + k * step) * 1e9) / 1e9;
        add({x[0], x[1], x[2], x[3]});
      }
    }
  }
  return out;
}

MarksValidation validate_marks(const std::vector<MarksFrame>& frames, const MarksValidationOptions& options,
                               const MarkTruthFunction& truth) {
  options.validate();
  if (frames.empty()) throw InputError("", 0, "frames", "no frames to validate");
  const FrameGeometry& geom = options.extraction.frame;
  for (const MarksFrame& f : frames) {
    if (f.image.empty()) throw InputError(f.name, 0, "image", "the frame is empty (no pixels)");
    if (f.image.cols != frames[0].image.cols || f.image.rows != frames[0].image.rows) {
      throw InputError(f.name, 0, "image",
                       "frames differ in size: " + std::to_string(f.image.cols) + " x " +
                           std::to_string(f.image.rows) + " here, " + std::to_string(frames[0].image.cols) +
                           " x " + std::to_string(frames[0].image.rows) + " in " + frames[0].name);
    }
    if (f.image.cols != geom.width || f.image.rows != geom.height) {
      throw InputError(f.name, 0, "image",
                       "the frame is " + std::to_string(f.image.cols) + " x " + std::to_string(f.image.rows) +
                           " px but the frame geometry is " + std::to_string(geom.width) + " x " +
                           std::to_string(geom.height) + " (set --width/--height)");
    }
    f.settings.validate(f.name, "settings");
  }
  const int n = static_cast<int>(frames.size());
  MarksValidation out;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < i; ++j) {
      if (same(frames[static_cast<size_t>(i)].settings, frames[static_cast<size_t>(j)].settings)) {
        throw InputError(frames[static_cast<size_t>(i)].name, 0, "settings",
                         "same settings as " + frames[static_cast<size_t>(j)].name);
      }
    }
    if (same(frames[static_cast<size_t>(i)].settings, SweetSpotSettings{})) out.reference_frame = i;
  }
  if (out.reference_frame < 0) {
    throw InputError("", 0, "settings", "no reference frame: one frame must have settings 0,0,0,0 (SPEC §3)");
  }

  // Extraction, frames in parallel.
  std::vector<MarkExtraction> ex(frames.size());
  cv::parallel_for_(cv::Range(0, n), [&](const cv::Range& r) {
    for (int i = r.start; i < r.end; ++i)
      ex[static_cast<size_t>(i)] = extract_marks(frames[static_cast<size_t>(i)].image, options.extraction);
  });
  // Each frame's centroids, once: every match reads them.
  std::vector<std::vector<Eigen::Vector2d>> centroids(frames.size());
  for (size_t i = 0; i < frames.size(); ++i) {
    for (const ExtractedMark& m : ex[i].marks) centroids[i].push_back(m.centroid_px);
  }
  auto points = [&](int i) -> const std::vector<Eigen::Vector2d>& {
    return centroids[static_cast<size_t>(i)];
  };

  // Label propagation: breadth first over neighbour steps, each set from its
  // start, sets joined by a bridge.
  std::vector<std::vector<int>> labels(frames.size());
  std::vector<int> parent(frames.size(), -2);  // -2: not reached
  std::vector<int> unmatched(frames.size(), 0);
  std::vector<char> model_assisted(frames.size(), 0);
  int fresh = 0;
  // Where the child's marks were in the parent frame by the model (F of
  // SPEC §3): the start of the match across the bridge, and the fallback of
  // a neighbour match that explains too few marks. Only the settings are
  // used, never the renderer's truth.
  auto predicted_in = [&](int child, int par) {
    const SweetSpotMap c(geom, frames[static_cast<size_t>(child)].settings);
    const SweetSpotMap p(geom, frames[static_cast<size_t>(par)].settings);
    std::vector<Eigen::Vector2d> out;
    for (const Eigen::Vector2d& q : points(child))
      out.push_back(p.frame_from_reference(c.reference_from_frame(q).pixel).pixel);
    return out;
  };
  // Where the parent's marks will be in the child when the parent's own
  // parent lies on the same line of the sweep (calib/mark_tracks.h): their
  // measured trajectories continued by one step. Empty otherwise.
  auto on_line = [&](int a, int b, int c) {
    if (a < 0 || b < 0 || c < 0) return false;
    const Eigen::Vector4d ab =
        vec(frames[static_cast<size_t>(a)].settings) - vec(frames[static_cast<size_t>(b)].settings);
    const Eigen::Vector4d bc =
        vec(frames[static_cast<size_t>(b)].settings) - vec(frames[static_cast<size_t>(c)].settings);
    return (ab - bc).cwiseAbs().maxCoeff() < 1e-6;
  };
  auto extrapolated = [&](int child, int par) {
    const int gp = parent[static_cast<size_t>(par)];
    if (!on_line(child, par, gp)) return std::vector<Eigen::Vector2d>{};
    const int ggp = parent[static_cast<size_t>(gp)];
    const LabelledMarks last{points(par), labels[static_cast<size_t>(par)]},
        before{points(gp), labels[static_cast<size_t>(gp)]};
    if (!on_line(par, gp, ggp)) return extrapolate_marks(last, before);
    const LabelledMarks before_that{points(ggp), labels[static_cast<size_t>(ggp)]};
    return extrapolate_marks(last, before, &before_that);
  };
  auto label_from = [&](int child, int par, bool bridge) {
    const std::vector<Eigen::Vector2d>& pp = points(par);
    const std::vector<Eigen::Vector2d>& pc = points(child);
    LabelMatch m;
    bool assisted = bridge;
    if (bridge) {
      m = match_labels_predicted(pp, pc, predicted_in(child, par), options.matching);
    } else {
      m = match_labels(pp, pc, options.matching);
      // Matched again from the parent extrapolated along the sweep line
      // (the same marks moved, so the same indices), with no registration.
      // The tracks win ties, and they win when the plain match disagrees
      // with them while matching not many more: a registration can lock
      // onto marks shifted by one along their lines and match as many
      // (EZ -0.68 -> -0.78 of the second start with 2 x 2 supersampling:
      // 46 matched, 5.1 px from the tracks, all wrong; from the tracks 43
      // matched, 1.0 px, right). Using the tracks only to fill in what the
      // plain match left unmatched gave wrong labels (a mark entering next
      // to a track whose mark has left), so it is one match or the other.
      const std::vector<Eigen::Vector2d> ahead = extrapolated(child, par);
      if (!ahead.empty()) {
        LabelMatch e = match_labels_predicted(ahead, pc, pc, options.matching);
        const double off_plain = median_distance_to(ahead, pc, m),
                     off_tracks = median_distance_to(ahead, pc, e);
        const bool disagrees = off_plain > 2.0 * off_tracks && 10 * e.matched >= 9 * m.matched;
        if (e.matched >= m.matched || disagrees) m = std::move(e);
      }
      const double explained = static_cast<double>(m.matched) /
                               static_cast<double>(std::max<size_t>(1, std::min(pp.size(), pc.size())));
      // Fewer matches than a homography needs cannot be checked by any
      // registration (one mark left at EY 0.93 was given a wrong label).
      const bool too_few = m.matched < 4;
      if (too_few || explained < options.min_explained) {
        const LabelMatch f = match_labels_predicted(pp, pc, predicted_in(child, par), options.matching);
        if (too_few || f.matched > m.matched) m = f, assisted = true;
      }
    }
    std::vector<int>& l = labels[static_cast<size_t>(child)];
    l.assign(m.template_of.size(), -1);
    for (size_t j = 0; j < l.size(); ++j) {
      l[j] = m.template_of[j] >= 0 ? labels[static_cast<size_t>(par)][static_cast<size_t>(m.template_of[j])]
                                   : fresh++;
    }
    unmatched[static_cast<size_t>(child)] = m.unmatched;
    parent[static_cast<size_t>(child)] = par;
    model_assisted[static_cast<size_t>(child)] = assisted;
  };
  auto spread = [&](int from) {
    std::deque<int> queue{from};
    while (!queue.empty()) {
      const int a = queue.front();
      queue.pop_front();
      for (int b = 0; b < n; ++b) {
        if (parent[static_cast<size_t>(b)] != -2) continue;
        if (!neighbours(frames[static_cast<size_t>(a)].settings, frames[static_cast<size_t>(b)].settings,
                        options.step))
          continue;
        label_from(b, a, false);
        queue.push_back(b);
      }
    }
  };
  // The reference frame's set: start from its frame with the most marks.
  {
    std::vector<int> set{out.reference_frame};
    std::vector<char> in(frames.size(), 0);
    in[static_cast<size_t>(out.reference_frame)] = 1;
    for (size_t k = 0; k < set.size(); ++k) {
      for (int b = 0; b < n; ++b) {
        if (!in[static_cast<size_t>(b)] &&
            neighbours(frames[static_cast<size_t>(set[k])].settings, frames[static_cast<size_t>(b)].settings,
                       options.step)) {
          in[static_cast<size_t>(b)] = 1;
          set.push_back(b);
        }
      }
    }
    int start = out.reference_frame;
    for (int i : set) {
      if (ex[static_cast<size_t>(i)].marks.size() > ex[static_cast<size_t>(start)].marks.size()) start = i;
    }
    out.start_frame = start;
    parent[static_cast<size_t>(start)] = -1;
    std::vector<int>& l = labels[static_cast<size_t>(start)];
    for (size_t j = 0; j < ex[static_cast<size_t>(start)].marks.size(); ++j) l.push_back(fresh++);
    spread(start);
  }
  // Other sets, through a bridge each.
  for (;;) {
    int from = -1, to = -1;
    for (int i = 0; i < n; ++i) {
      if (parent[static_cast<size_t>(i)] != -2 ||
          !same(frames[static_cast<size_t>(i)].settings, options.bridge_from))
        continue;
      for (int j = 0; j < n; ++j) {
        if (parent[static_cast<size_t>(j)] != -2 &&
            same(frames[static_cast<size_t>(j)].settings, options.bridge_to))
          from = i, to = j;
      }
    }
    if (from < 0) {
      double best = std::numeric_limits<double>::infinity();
      for (int i = 0; i < n; ++i) {
        if (parent[static_cast<size_t>(i)] != -2) continue;
        for (int j = 0; j < n; ++j) {
          if (parent[static_cast<size_t>(j)] == -2) continue;
          const double d =
              (vec(frames[static_cast<size_t>(i)].settings) - vec(frames[static_cast<size_t>(j)].settings))
                  .norm();
          if (d < best) best = d, from = i, to = j;
        }
      }
    }
    if (from < 0) break;
    label_from(from, to, true);
    spread(from);
  }

  // Prediction from the all-zero frame with F, and the scores.
  const int ref = out.reference_frame;
  std::map<int, Eigen::Vector2d> ref_pos;
  std::map<int, int> ref_truth;
  for (size_t j = 0; j < labels[static_cast<size_t>(ref)].size(); ++j) {
    const Eigen::Vector2d p = ex[static_cast<size_t>(ref)].marks[j].centroid_px;
    ref_pos[labels[static_cast<size_t>(ref)][j]] = p;
    if (truth) ref_truth[labels[static_cast<size_t>(ref)][j]] = truth(SweetSpotSettings{}, p);
  }
  std::vector<double> px, py, mx, my, dist;
  int correct = 0, possible = 0;
  std::set<int> ref_ids;
  for (const auto& [label, t] : ref_truth) {
    if (t >= 0) ref_ids.insert(t);
  }
  for (int i = 0; i < n; ++i) {
    const MarksFrame& f = frames[static_cast<size_t>(i)];
    const SweetSpotMap map(geom, f.settings);
    MarksFrameSummary s;
    s.name = f.name;
    s.settings = f.settings;
    s.marks = static_cast<int>(ex[static_cast<size_t>(i)].marks.size());
    s.unmatched = unmatched[static_cast<size_t>(i)];
    s.parent = parent[static_cast<size_t>(i)];
    s.model_assisted = model_assisted[static_cast<size_t>(i)] != 0;
    for (size_t j = 0; j < labels[static_cast<size_t>(i)].size(); ++j) {
      const int label = labels[static_cast<size_t>(i)][j];
      const auto it = ref_pos.find(label);
      if (it == ref_pos.end()) continue;
      MarkPosition p;
      p.frame = i;
      p.label = label;
      p.measured = ex[static_cast<size_t>(i)].marks[j].centroid_px;
      p.predicted = map.frame_from_reference(it->second).pixel;
      if (truth) {
        p.truth = truth(f.settings, p.measured);
        p.correct = p.truth >= 0 && p.truth == ref_truth[label];
        correct += p.correct;
      }
      px.push_back(p.predicted.x());
      py.push_back(p.predicted.y());
      mx.push_back(p.measured.x());
      my.push_back(p.measured.y());
      dist.push_back((p.measured - p.predicted).norm());
      out.positions.push_back(p);
      ++s.positions;
    }
    if (truth) {
      // The most this frame could give: its extracted marks whose true mark
      // was also extracted in the reference frame.
      for (const ExtractedMark& m : ex[static_cast<size_t>(i)].marks) {
        const int t = truth(f.settings, m.centroid_px);
        if (t >= 0 && ref_ids.count(t)) ++possible;
      }
    }
    out.frames.push_back(s);
  }
  out.fit_x = fit_line(px, mx);
  out.fit_y = fit_line(py, my);
  if (!dist.empty()) {
    double sum = 0, sum2 = 0;
    for (double d : dist) sum += d, sum2 += d * d;
    const double m = sum / static_cast<double>(dist.size());
    out.mean_px = m;
    out.sd_px = dist.size() > 1
                    ? std::sqrt(std::max(0.0, (sum2 - sum * m) / static_cast<double>(dist.size() - 1)))
                    : 0.0;
    out.median_px = quantile(dist, 0.5, QuantileMethod::kLinear);
    out.p95_px = quantile(dist, 0.95, QuantileMethod::kLinear);
    out.max_px = *std::max_element(dist.begin(), dist.end());
    if (truth) out.labelled_correct = static_cast<double>(correct) / static_cast<double>(dist.size());
    if (truth) out.positions_possible = possible;
  }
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

MarksExperiment run_marks_experiment(const MarksExperimentOptions& o) {
  o.validate();
  const FrameGeometry& frame = o.validation.extraction.frame;
  MarksExperiment out;
  const CorridorScene scene = make_corridor_scene(o.corridor);
  const std::vector<SweetSpotSettings> settings =
      sweep_settings(o.starts, o.validation.step, o.steps, &out.skipped);

  auto t0 = std::chrono::steady_clock::now();
  std::vector<MarksFrame> frames(settings.size());
  for (size_t i = 0; i < settings.size(); ++i)
    frames[i].settings = settings[i], frames[i].name = settings[i].to_string();
  const int count = static_cast<int>(frames.size());
  if (o.direct) {
    cv::parallel_for_(cv::Range(0, count), [&](const cv::Range& r) {
      for (int i = r.start; i < r.end; ++i) {
        const SweetSpotViewMap vm(frame, frames[static_cast<size_t>(i)].settings);
        frames[static_cast<size_t>(i)].image = to_grey8(render_corridor_frame(scene, vm, o.render).image);
      }
    });
    out.render_seconds = seconds_since(t0);
  } else {
    const auto faces_grey = render_corridor_cube_faces(scene, o.face_px, o.render);
    CubeFaces faces(o.face_px, CV_8UC3);
    for (Face f : kAllFaces) faces.set(f, faces_grey.at(f));
    const StitchOptions so;
    faces.refresh_borders(Stitcher(WarpTable::build(SweetSpotViewMap(frame, {}), o.face_px, 1), so)
                              .background_for(faces.type()));
    out.render_seconds = seconds_since(t0);
    t0 = std::chrono::steady_clock::now();
    cv::parallel_for_(cv::Range(0, count), [&](const cv::Range& r) {
      StitchOptions one;
      one.threads = 1;
      for (int i = r.start; i < r.end; ++i) {
        const SweetSpotViewMap vm(frame, frames[static_cast<size_t>(i)].settings);
        const Stitcher stitcher(WarpTable::build(vm, o.face_px, 1), one);
        cv::Mat colour;
        stitcher.remap_only(faces, colour);
        cv::cvtColor(colour, frames[static_cast<size_t>(i)].image, cv::COLOR_BGR2GRAY);
      }
    });
    out.stitch_seconds = seconds_since(t0);
  }
  t0 = std::chrono::steady_clock::now();
  out.validation = validate_marks(frames, o.validation, corridor_truth(scene, frame));
  out.validate_seconds = seconds_since(t0);
  if (o.keep_frames) out.frames = std::move(frames);
  return out;
}

}  // namespace dome
