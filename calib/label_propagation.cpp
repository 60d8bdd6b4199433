#include "calib/label_propagation.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <stdexcept>
#include <utility>

#include "calib/mark_tracks.h"
#include "projection/core/statistics.h"

namespace dome {

Eigen::Vector4d settings_vector(const SweetSpotSettings& s) { return {s.ey, s.ez, s.ly, s.lz}; }

bool same_settings(const SweetSpotSettings& a, const SweetSpotSettings& b, double tolerance) {
  return (settings_vector(a) - settings_vector(b)).cwiseAbs().maxCoeff() < tolerance;
}

bool neighbour_settings(const SweetSpotSettings& a, const SweetSpotSettings& b,
                        const MarksValidationOptions& o) {
  const Eigen::Vector4d d = (settings_vector(a) - settings_vector(b)).cwiseAbs();
  int moved = 0;
  for (int i = 0; i < 4; ++i) {
    if (std::abs(d[i] - o.step) < o.step_tolerance) {
      ++moved;
    } else if (d[i] > o.settings_tolerance) {
      return false;
    }
  }
  return moved == 1;
}

namespace {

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

LabelPropagation::LabelPropagation(std::vector<SweetSpotSettings> settings,
                                   std::vector<std::vector<Eigen::Vector2d>> marks,
                                   const MarksValidationOptions& options)
    : settings_(std::move(settings)), marks_(std::move(marks)), options_(options), frames_(settings_.size()) {
  if (marks_.size() != settings_.size())
    throw std::invalid_argument("LabelPropagation: one list of marks per frame");
}

bool LabelPropagation::neighbours(int a, int b) const {
  return neighbour_settings(settings_[index(a)], settings_[index(b)], options_);
}

int LabelPropagation::propagate_from(int reference) {
  const int first = richest_in_set(reference);
  start(first);
  spread(first);
  while (bridge()) {
  }
  return first;
}

int LabelPropagation::richest_in_set(int frame) const {
  std::vector<int> set{frame};
  std::vector<char> in(settings_.size(), 0);
  in[index(frame)] = 1;
  for (size_t k = 0; k < set.size(); ++k) {
    for (int b = 0; b < count(); ++b) {
      if (!in[index(b)] && neighbours(set[k], b)) {
        in[index(b)] = 1;
        set.push_back(b);
      }
    }
  }
  int richest = frame;
  for (int i : set) {
    if (points(i).size() > points(richest).size()) richest = i;
  }
  return richest;
}

void LabelPropagation::start(int frame) {
  FrameLabels& f = frames_[index(frame)];
  f.parent = FrameLabels::kStart;
  f.labels.clear();
  for (size_t j = 0; j < points(frame).size(); ++j) f.labels.push_back(fresh_++);
}

void LabelPropagation::label_from(int child, int parent, bool bridge) {
  bool assisted = bridge;
  const LabelMatch m = bridge ? match_labels_predicted(points(parent), points(child),
                                                       predicted_in(child, parent), options_.matching)
                              : neighbour_match(child, parent, &assisted);
  const std::vector<int>& from = frames_[index(parent)].labels;
  FrameLabels& f = frames_[index(child)];
  f.labels.assign(m.template_of.size(), -1);
  for (size_t j = 0; j < f.labels.size(); ++j)
    f.labels[j] = m.template_of[j] >= 0 ? from[static_cast<size_t>(m.template_of[j])] : fresh_++;
  f.unmatched = m.unmatched;
  f.parent = parent;
  f.model_assisted = assisted;
}

void LabelPropagation::spread(int from) {
  std::deque<int> queue{from};
  while (!queue.empty()) {
    const int a = queue.front();
    queue.pop_front();
    for (int b = 0; b < count(); ++b) {
      if (reached(b) || !neighbours(a, b)) continue;
      label_from(b, a, false);
      queue.push_back(b);
    }
  }
}

bool LabelPropagation::bridge() {
  std::pair<int, int> b = named_bridge();
  if (b.first < 0) b = closest_bridge();
  if (b.first < 0) return false;
  label_from(b.first, b.second, true);
  spread(b.first);
  return true;
}

// The bridge of the options (SPEC §5): an unreached frame with settings
// bridge_from and a reached one with bridge_to, or (-1, -1).
std::pair<int, int> LabelPropagation::named_bridge() const {
  std::pair<int, int> b{-1, -1};
  for (int i = 0; i < count(); ++i) {
    if (reached(i) || !same_settings(settings_[index(i)], options_.bridge_from, options_.settings_tolerance))
      continue;
    for (int j = 0; j < count(); ++j) {
      if (reached(j) && same_settings(settings_[index(j)], options_.bridge_to, options_.settings_tolerance))
        b = {i, j};
    }
  }
  return b;
}

// The unreached and the reached frame whose settings are closest, or (-1, -1)
// when every frame is reached.
std::pair<int, int> LabelPropagation::closest_bridge() const {
  std::pair<int, int> b{-1, -1};
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i < count(); ++i) {
    if (reached(i)) continue;
    for (int j = 0; j < count(); ++j) {
      if (!reached(j)) continue;
      const double d = (settings_vector(settings_[index(i)]) - settings_vector(settings_[index(j)])).norm();
      if (d < best) best = d, b = {i, j};
    }
  }
  return b;
}

// A neighbour match: the registration or the tracks, and F's prediction
// when they explain too few marks (sets *assisted then).
LabelMatch LabelPropagation::neighbour_match(int child, int parent, bool* assisted) const {
  const std::vector<Eigen::Vector2d>& pp = points(parent);
  const std::vector<Eigen::Vector2d>& pc = points(child);
  LabelMatch m = registered_or_tracked(child, parent);
  const double explained = static_cast<double>(m.matched) /
                           static_cast<double>(std::max<size_t>(1, std::min(pp.size(), pc.size())));
  // Fewer matches than a homography needs cannot be checked by any
  // registration (one mark left at EY 0.93 was given a wrong label).
  const bool too_few = m.matched < options_.min_checked_matches;
  if (too_few || explained < options_.min_explained) {
    LabelMatch f = match_labels_predicted(pp, pc, predicted_in(child, parent), options_.matching);
    if (too_few || f.matched > m.matched) m = std::move(f), *assisted = true;
  }
  return m;
}

// The plain match (MatchLabels' registration), or the match from the parent
// extrapolated along the sweep line.
LabelMatch LabelPropagation::registered_or_tracked(int child, int parent) const {
  const std::vector<Eigen::Vector2d>& pc = points(child);
  LabelMatch m = match_labels(points(parent), pc, options_.matching);
  // Matched again from the parent extrapolated along the sweep line (the
  // same marks moved, so the same indices), with no registration. The
  // tracks win ties, and they win when the plain match disagrees with them
  // while matching not many more: a registration can lock onto marks
  // shifted by one along their lines and match as many (EZ -0.68 -> -0.78
  // of the second start with 2 x 2 supersampling: 46 matched, 5.1 px from
  // the tracks, all wrong; from the tracks 43 matched, 1.0 px, right). Using
  // the tracks only to fill in what the plain match left unmatched gave
  // wrong labels (a mark entering next to a track whose mark has left), so
  // it is one match or the other.
  const std::vector<Eigen::Vector2d> ahead = extrapolated(child, parent);
  if (ahead.empty()) return m;
  LabelMatch e = match_labels_predicted(ahead, pc, pc, options_.matching);
  const double off_plain = median_distance_to(ahead, pc, m), off_tracks = median_distance_to(ahead, pc, e);
  // "Not many more": e.matched >= 9/10 m.matched, in integers.
  const bool disagrees =
      off_plain > options_.track_disagreement * off_tracks &&
      options_.track_matched_denominator * e.matched >= options_.track_matched_numerator * m.matched;
  if (e.matched >= m.matched || disagrees) return e;
  return m;
}

// Where the child's marks were in the parent frame by the model (F of
// SPEC §3): the start of the match across the bridge, and the fallback of a
// neighbour match that explains too few marks. Only the settings are used,
// never the renderer's truth.
std::vector<Eigen::Vector2d> LabelPropagation::predicted_in(int child, int parent) const {
  const FrameGeometry& geom = options_.extraction.frame;
  const SweetSpotMap c(geom, settings_[index(child)]);
  const SweetSpotMap p(geom, settings_[index(parent)]);
  std::vector<Eigen::Vector2d> out;
  for (const Eigen::Vector2d& q : points(child))
    out.push_back(p.frame_from_reference(c.reference_from_frame(q).pixel).pixel);
  return out;
}

// Frames a, b, c one step apart each on one line of the sweep.
bool LabelPropagation::on_line(int a, int b, int c) const {
  if (a < 0 || b < 0 || c < 0) return false;
  const Eigen::Vector4d ab = settings_vector(settings_[index(a)]) - settings_vector(settings_[index(b)]);
  const Eigen::Vector4d bc = settings_vector(settings_[index(b)]) - settings_vector(settings_[index(c)]);
  return (ab - bc).cwiseAbs().maxCoeff() < options_.step_tolerance;
}

// Where the parent's marks will be in the child when the parent's own
// parent lies on the same line of the sweep (calib/mark_tracks.h): their
// measured trajectories continued by one step. Empty otherwise.
std::vector<Eigen::Vector2d> LabelPropagation::extrapolated(int child, int parent) const {
  const int gp = frames_[index(parent)].parent;
  if (!on_line(child, parent, gp)) return {};
  const int ggp = frames_[index(gp)].parent;
  const LabelledMarks last{points(parent), frames_[index(parent)].labels},
      before{points(gp), frames_[index(gp)].labels};
  if (!on_line(parent, gp, ggp)) return extrapolate_marks(last, before, nullptr, options_.track_neighbours);
  const LabelledMarks before_that{points(ggp), frames_[index(ggp)].labels};
  return extrapolate_marks(last, before, &before_that, options_.track_neighbours);
}

}  // namespace dome
