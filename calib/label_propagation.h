#pragma once
// Label propagation over frames of known settings (SPEC §5, thesis section
// 4.2.2): the marks of one start frame get fresh labels, which spread
// breadth first to every frame one settings step away (one variable moved by
// MarksValidationOptions::step), matched with MatchLabels
// (calib/label_matching.h) or along the marks' tracks (calib/mark_tracks.h).
// Sets of frames that no chain of steps joins are reached through a bridge,
// matched from the sweet-spot model's prediction (F, SPEC §3). A mark that
// its match leaves without a partner gets a fresh label.

#include <Eigen/Core>
#include <utility>
#include <vector>

#include "calib/label_matching.h"
#include "calib/marks_experiment.h"
#include "projection/sweet_spot.h"

namespace dome {

// (EY, EZ, LY, LZ).
Eigen::Vector4d settings_vector(const SweetSpotSettings& s);

// No variable differs by more than `tolerance` (settings units).
bool same_settings(const SweetSpotSettings& a, const SweetSpotSettings& b, double tolerance);

// Exactly one variable moved by options.step (within step_tolerance), the
// others unchanged (within settings_tolerance): frames one sweep step apart.
bool neighbour_settings(const SweetSpotSettings& a, const SweetSpotSettings& b,
                        const MarksValidationOptions& options);

// The labels of one frame's marks and how they were found.
struct FrameLabels {
  static constexpr int kUnreached = -2;
  static constexpr int kStart = -1;
  std::vector<int> labels;      // per mark, in the frame's order
  int parent = kUnreached;      // frame matched against, kStart or kUnreached
  int unmatched = 0;            // marks the match left without a partner (they got fresh labels)
  bool model_assisted = false;  // matched from F's prediction (the bridge, or a failed registration)
};

class LabelPropagation {
 public:
  // One settings vector and one list of mark centroids (frame pixels) per
  // frame. F's predictions use options.extraction.frame.
  LabelPropagation(std::vector<SweetSpotSettings> settings, std::vector<std::vector<Eigen::Vector2d>> marks,
                   const MarksValidationOptions& options);

  // Labels every frame: from the richest frame of `reference`'s set, then
  // the other sets through bridges. Returns the start frame.
  int propagate_from(int reference);

  // The frame with the most marks among those that neighbour steps join to
  // `frame` (ties: the first found breadth first from `frame`).
  int richest_in_set(int frame) const;
  // Fresh labels for every mark of `frame`, the root of its set.
  void start(int frame);
  // Labels `child` from `parent`'s marks: a neighbour match, or with
  // `bridge` a match from F's prediction.
  void label_from(int child, int parent, bool bridge);
  // Breadth first from `from`: every unreached neighbour is labelled from
  // the frame that reached it.
  void spread(int from);
  // Labels one unreached set through a bridge and spreads it; false when
  // every frame is reached.
  bool bridge();

  bool reached(int frame) const { return frames_[index(frame)].parent != FrameLabels::kUnreached; }
  const std::vector<FrameLabels>& frames() const { return frames_; }

 private:
  static size_t index(int frame) { return static_cast<size_t>(frame); }
  int count() const { return static_cast<int>(settings_.size()); }
  const std::vector<Eigen::Vector2d>& points(int frame) const { return marks_[index(frame)]; }
  bool neighbours(int a, int b) const;

  LabelMatch neighbour_match(int child, int parent, bool* assisted) const;
  LabelMatch registered_or_tracked(int child, int parent) const;
  std::vector<Eigen::Vector2d> predicted_in(int child, int parent) const;
  std::vector<Eigen::Vector2d> extrapolated(int child, int parent) const;
  bool on_line(int a, int b, int c) const;
  std::pair<int, int> named_bridge() const;
  std::pair<int, int> closest_bridge() const;

  std::vector<SweetSpotSettings> settings_;
  std::vector<std::vector<Eigen::Vector2d>> marks_;
  MarksValidationOptions options_;
  std::vector<FrameLabels> frames_;
  int fresh_ = 0;  // the next unused label
};

}  // namespace dome
