// Tests of label matching (SPEC §5, thesis Algorithm 4.2) on the corridor's
// marks drawn with F (SPEC §3) for neighbouring settings: the truth is the
// mark id, known without any matching.
#include "calib/label_matching.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <map>
#include <random>
#include <string>

#include "calib/corridor.h"
#include "calib/mark_tracks.h"
#include "projection/core/error.h"
#include "projection/ideal_lens.h"
#include "projection/sweet_spot.h"
#include "tests/calib/drawn_marks_util.h"
#include "tests/input_error_check.h"

namespace dome {
namespace {

using test::drawn;
using test::Marks;

struct Score {
  int right = 0, wrong = 0, unmatched = 0, matchable_unmatched = 0;
};

Score score(const Marks& templ, const Marks& other, const std::vector<int>& template_of) {
  std::map<int, int> index_of;
  for (size_t i = 0; i < templ.id.size(); ++i) index_of[templ.id[i]] = static_cast<int>(i);
  Score s;
  for (size_t j = 0; j < other.id.size(); ++j) {
    const auto it = index_of.find(other.id[j]);
    const int truth = it == index_of.end() ? -1 : it->second;
    if (template_of[j] < 0) {
      ++s.unmatched;
      s.matchable_unmatched += truth >= 0;
    } else if (template_of[j] == truth) {
      ++s.right;
    } else {
      ++s.wrong;
    }
  }
  return s;
}

// The thesis's case (section 4.2.2): one 0.1 step of EY moves the packed
// centre by ~33 px, three mark spacings, so nearest distance labels most of
// it wrongly; MatchLabels labels every mark.
TEST(LabelMatching, NeighbourFramesWhereNearestDistanceFailsInTheCentre) {
  const Marks a = drawn({0.1, 0, 0, 0});
  const Marks b = drawn({0.2, 0, 0, 0});
  ASSERT_GE(a.px.size(), 45u);
  const Score nearest = score(a, b, nearest_template(a.px, b.px));
  EXPECT_GE(nearest.wrong, 20);  // measured 28 of 55
  const LabelMatch m = match_labels(a.px, b.px);
  const Score s = score(a, b, m.template_of);
  EXPECT_EQ(s.wrong, 0);
  EXPECT_EQ(s.matchable_unmatched, 0);
  EXPECT_EQ(m.matched, s.right);
  EXPECT_EQ(m.unmatched, s.unmatched);
  // What the correction leaves: a few px where peripheral marks are sparse
  // (measured 2.8), well inside their gates of 0.4 of the mark spacing.
  EXPECT_LT(m.rms_px, 5.0);
  std::printf("nearest distance: %d wrong of %zu; MatchLabels: %d right, %d unmatched\n", nearest.wrong,
              b.px.size(), s.right, s.unmatched);
}

// One step of each variable, each way, around both starts of SPEC §5.
TEST(LabelMatching, EveryVariableStepAroundBothStarts) {
  for (const SweetSpotSettings& start :
       {SweetSpotSettings{0, 0, 0, 0}, SweetSpotSettings{0.43, -0.28, 0, -0.6}}) {
    for (int v = 0; v < 4; ++v) {
      for (double step : {-0.1, 0.1}) {
        SweetSpotSettings next = start;
        double* x[4] = {&next.ey, &next.ez, &next.ly, &next.lz};
        *x[v] += step;
        const Marks a = drawn(start), b = drawn(next);
        const Score s = score(a, b, match_labels(a.px, b.px).template_of);
        EXPECT_EQ(s.wrong, 0) << start.to_string() << " -> " << next.to_string();
        EXPECT_LE(s.matchable_unmatched, 2) << start.to_string() << " -> " << next.to_string();
      }
    }
  }
}

// Marks hidden in the other frame (the chair, a dropped cut mark) and marks
// that appear only there: never a wrong label, and the new ones unmatched.
TEST(LabelMatching, MissingAndNewMarksAreReportedUnmatchedNeverMislabelled) {
  const Marks a = drawn({0, 0, 0, 0});
  const Marks full = drawn({0, 0, 0, 0.1});
  Marks b, templ;
  std::mt19937 rng(7);
  for (size_t j = 0; j < full.px.size(); ++j) {
    if (j % 5 == 2) continue;  // every fifth mark hidden in the other frame
    b.px.push_back(full.px[j]);
    b.id.push_back(full.id[j]);
  }
  for (size_t i = 0; i < a.px.size(); ++i) {
    if (i % 7 == 4) continue;  // and some only in the other frame
    templ.px.push_back(a.px[i]);
    templ.id.push_back(a.id[i]);
  }
  // Two spurious marks in the other frame, far from any mark.
  b.px.push_back({150.0, 300.0});
  b.id.push_back(-100);
  b.px.push_back({880.0, 640.0});
  b.id.push_back(-101);
  const LabelMatch m = match_labels(templ.px, b.px);
  const Score s = score(templ, b, m.template_of);
  EXPECT_EQ(s.wrong, 0);
  EXPECT_GE(s.right, static_cast<int>(b.px.size()) - 12);
  EXPECT_EQ(m.template_of[b.px.size() - 1], -1);
  EXPECT_EQ(m.template_of[b.px.size() - 2], -1);
  EXPECT_EQ(m.unmatched, s.unmatched);
  EXPECT_GE(m.unmatched, 2 + static_cast<int>(a.px.size() / 7) - 1);
}

// The LZ -0.5 -> -0.6 step of the second start with the first marks 1.4 m
// from the near end: the step is a radial zoom, which a homography cannot
// follow at the periphery, and the near wall/floor marks at the frame's sides
// are 220 px from any other mark, so step 2 has no neighbour to correct them
// by. Measured: step 2 leaves both unmatched (its registration misses them by
// more than their 60 px gate), the cubic warp of step 3 labels them.
TEST(LabelMatching, LeftoversFollowANonProjectiveZoomAtThePeriphery) {
  CorridorOptions corridor;
  corridor.first_mark_m = 1.4;
  const Marks a = drawn({0.43, -0.28, 0, -0.5}, corridor), b = drawn({0.43, -0.28, 0, -0.6}, corridor);
  LabelMatchOptions without;
  without.match_leftovers = false;
  const Score s2 = score(a, b, match_labels(a.px, b.px, without).template_of);
  const Score s3 = score(a, b, match_labels(a.px, b.px).template_of);
  EXPECT_EQ(s2.wrong, 0);
  EXPECT_EQ(s3.wrong, 0);
  EXPECT_GE(s2.matchable_unmatched, 2);
  EXPECT_EQ(s3.matchable_unmatched, 0);
  std::printf("step 2 only: %d matchable unmatched; with step 3: %d\n", s2.matchable_unmatched,
              s3.matchable_unmatched);
}

// The last LZ step of the second start, -0.8 -> -0.9: the lens nears the
// screen and the zoom accelerates. Started from the marks' trajectories over
// -0.6 to -0.8 continued by one step (calib/mark_tracks.h), the matching
// labels every mark that is in both frames, and none wrongly.
TEST(LabelMatching, ExtrapolatedTrajectoriesFollowTheLastLzStep) {
  const Marks m6 = drawn({0.43, -0.28, 0, -0.6}), m7 = drawn({0.43, -0.28, 0, -0.7});
  const Marks m8 = drawn({0.43, -0.28, 0, -0.8}), m9 = drawn({0.43, -0.28, 0, -0.9});
  const LabelledMarks l6{m6.px, m6.id}, l7{m7.px, m7.id}, l8{m8.px, m8.id};
  const std::vector<Eigen::Vector2d> ahead = extrapolate_marks(l8, l7, &l6);
  ASSERT_EQ(ahead.size(), m8.px.size());
  Marks projected = m8;
  projected.px = ahead;
  const Score plain = score(m8, m9, match_labels(m8.px, m9.px).template_of);
  const Score tracked = score(projected, m9, match_labels(ahead, m9.px).template_of);
  EXPECT_GT(plain.wrong, 0);  // measured 3 (and 7 left unmatched): why the tracks are needed
  EXPECT_EQ(tracked.wrong, 0);
  EXPECT_EQ(tracked.matchable_unmatched, 0);
  std::printf(
      "LZ -0.8 -> -0.9: registration %d wrong, %d matchable unmatched; tracked %d wrong, %d unmatched\n",
      plain.wrong, plain.matchable_unmatched, tracked.wrong, tracked.matchable_unmatched);
}

// Two frames far apart (the bridge of SPEC §5) are matched from a
// prediction; without one, the registration must not invent labels.
TEST(LabelMatching, PredictedStartBridgesFramesFarApart) {
  const SweetSpotSettings from{0.43, -0.28, 0, -0.3}, to{0.4, 0, 0, 0};
  const Marks a = drawn(to), b = drawn(from);
  const FrameGeometry f;
  const SweetSpotMap ma(f, to), mb(f, from);
  std::vector<Eigen::Vector2d> pred;
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 0.5);  // a model that is not exact
  for (const Eigen::Vector2d& p : b.px) {
    pred.push_back(ma.frame_from_reference(mb.reference_from_frame(p).pixel).pixel +
                   Eigen::Vector2d(noise(rng), noise(rng)));
  }
  const Score s = score(a, b, match_labels_predicted(a.px, b.px, pred).template_of);
  EXPECT_EQ(s.wrong, 0);
  EXPECT_GE(s.right, static_cast<int>(b.px.size()) - 3);
}

TEST(LabelMatching, EmptyListsLeaveEverythingUnmatched) {
  const Marks a = drawn({0, 0, 0, 0});
  const LabelMatch m = match_labels({}, a.px);
  EXPECT_EQ(m.unmatched, static_cast<int>(a.px.size()));
  EXPECT_EQ(match_labels(a.px, {}).matched, 0);
  LabelMatchOptions bad;
  bad.gate_fraction = 0.7;
  EXPECT_THROW(match_labels(a.px, a.px, bad), InputError);
}

// Each option that steers the matching is checked, and the error names the
// field (apps/dome maps field names to flags).
TEST(LabelMatching, OptionsNameTheFieldTheyReject) {
  EXPECT_EQ(test::rejected_field(LabelMatchOptions{}), "");
  LabelMatchOptions o;
  o.registration_fraction = 0.0;
  EXPECT_EQ(test::rejected_field(o), "registration_fraction");
  o = {};
  o.min_registration_marks = 3;  // fewer than a homography needs
  EXPECT_EQ(test::rejected_field(o), "min_registration_marks");
  o = {};
  o.shift_radius_px = -1.5;
  EXPECT_EQ(test::rejected_field(o), "shift_radius_px");
  o = {};
  o.leftover_min_matches = 9;  // fewer than the cubic warp's 10 coefficients
  EXPECT_EQ(test::rejected_field(o), "leftover_min_matches");
  o.leftover_min_matches = 10;
  EXPECT_EQ(test::rejected_field(o), "");
  o.leftover_rounds = 0;
  EXPECT_EQ(test::rejected_field(o), "leftover_rounds");
}

}  // namespace
}  // namespace dome
