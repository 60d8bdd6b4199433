// Tests of label propagation over frames of known settings (SPEC §5) on the
// corridor's marks drawn with F: the truth is each mark's id, known without
// any matching, so a label is right when it names one mark in every frame.
#include "calib/label_propagation.h"

#include <gtest/gtest.h>

#include <map>
#include <set>
#include <vector>

#include "tests/calib/drawn_marks_util.h"

namespace dome {
namespace {

TEST(LabelPropagation, NeighboursDifferByOneStepInOneVariable) {
  const MarksValidationOptions o;  // step 0.1, tolerances 1e-6 and 1e-9
  EXPECT_TRUE(neighbour_settings({0, 0, 0, 0}, {0.1, 0, 0, 0}, o));
  EXPECT_TRUE(neighbour_settings({0.43, -0.28, 0, -0.6}, {0.43, -0.28, 0, -0.5}, o));
  EXPECT_TRUE(neighbour_settings({0, 0, 0, 0}, {0, 0, 0, -0.1 + 5e-7}, o));  // within step_tolerance
  EXPECT_FALSE(neighbour_settings({0, 0, 0, 0}, {0, 0, 0, -0.1 + 2e-6}, o));
  EXPECT_FALSE(neighbour_settings({0, 0, 0, 0}, {0.1, 0.1, 0, 0}, o));   // two variables
  EXPECT_FALSE(neighbour_settings({0, 0, 0, 0}, {0.2, 0, 0, 0}, o));     // two steps
  EXPECT_FALSE(neighbour_settings({0, 0, 0, 0}, {0.1, 0, 2e-9, 0}, o));  // another one moved a little
  EXPECT_FALSE(neighbour_settings({0, 0, 0, 0}, {0, 0, 0, 0}, o));       // none
  EXPECT_TRUE(same_settings({0.43, -0.28, 0, 0}, {0.43 + 5e-10, -0.28, 0, 0}, 1e-9));
  EXPECT_FALSE(same_settings({0.43, -0.28, 0, 0}, {0.43 + 2e-9, -0.28, 0, 0}, 1e-9));
}

struct Set {
  std::vector<SweetSpotSettings> settings;
  std::vector<test::Marks> marks;
};

// EY 0..0.4 and LZ 0.1 around the reference, and a second set of two LZ
// steps around (0.43, -0.28, 0, -0.3) that no step joins to the first: the
// options' bridge (0.43, -0.28, 0, -0.3) -> (0.4, 0, 0, 0) must join it.
Set two_sets() {
  Set s;
  s.settings = {{0.2, 0, 0, 0}, {0, 0, 0, 0},           {0.1, 0, 0, 0}, {0, 0, 0, 0.1},
                {0.3, 0, 0, 0}, {0.43, -0.28, 0, -0.4}, {0.4, 0, 0, 0}, {0.43, -0.28, 0, -0.3}};
  for (const SweetSpotSettings& x : s.settings) s.marks.push_back(test::drawn(x));
  return s;
}

TEST(LabelPropagation, LabelsNameOneMarkInEveryFrameAcrossStepsAndTheBridge) {
  const Set s = two_sets();
  std::vector<std::vector<Eigen::Vector2d>> px;
  for (const test::Marks& m : s.marks) px.push_back(m.px);
  const MarksValidationOptions o;
  LabelPropagation p(s.settings, px, o);
  const int start = p.propagate_from(1);
  // The start is the richest frame of the reference's set (not the second set's).
  for (int i : {0, 1, 2, 3, 4, 6})
    EXPECT_LE(s.marks[static_cast<size_t>(i)].px.size(), s.marks[static_cast<size_t>(start)].px.size());
  EXPECT_TRUE(start != 5 && start != 7);
  EXPECT_EQ(p.frames()[static_cast<size_t>(start)].parent, FrameLabels::kStart);
  // The bridge, and the step beyond it from the bridged frame.
  EXPECT_EQ(p.frames()[7].parent, 6);
  EXPECT_TRUE(p.frames()[7].model_assisted);
  EXPECT_EQ(p.frames()[5].parent, 7);
  EXPECT_FALSE(p.bridge());  // every frame reached
  // Every label names one mark wherever it is used, and a mark seen in two
  // frames has one label in both (unless left unmatched in one).
  std::map<int, int> mark_of_label;
  std::map<int, std::set<int>> labels_of_mark;
  int marks = 0, unmatched = 0;
  for (size_t i = 0; i < s.marks.size(); ++i) {
    const FrameLabels& f = p.frames()[i];
    ASSERT_NE(f.parent, FrameLabels::kUnreached) << i;
    ASSERT_EQ(f.labels.size(), s.marks[i].id.size());
    for (size_t j = 0; j < f.labels.size(); ++j) {
      const int id = s.marks[i].id[j];
      EXPECT_EQ(mark_of_label.emplace(f.labels[j], id).first->second, id)
          << "label " << f.labels[j] << " frame " << i;
      labels_of_mark[id].insert(f.labels[j]);
    }
    marks += static_cast<int>(f.labels.size());
    unmatched += f.unmatched;
  }
  size_t split = 0;
  for (const auto& [id, labels] : labels_of_mark) split += labels.size() - 1;
  EXPECT_LE(split,
            static_cast<size_t>(unmatched));  // a second label only where a match left a mark unmatched
  EXPECT_LT(unmatched, marks / 20);
}

// The options name the bridge; without them (settings not in the set) the
// closest pair of settings across the two sets is used, here the same
// frames (0.43, -0.28, 0, -0.3) -> (0.4, 0, 0, 0).
TEST(LabelPropagation, TheNamedBridgeWinsOverTheClosestPair) {
  const Set s = two_sets();
  std::vector<std::vector<Eigen::Vector2d>> px;
  for (const test::Marks& m : s.marks) px.push_back(m.px);
  MarksValidationOptions o;
  o.bridge_to = {0.3, 0, 0, 0};
  LabelPropagation named(s.settings, px, o);
  named.propagate_from(1);
  EXPECT_EQ(named.frames()[7].parent, 4);
  o.bridge_to = {0.9, 0, 0, 0};  // no such frame
  LabelPropagation closest(s.settings, px, o);
  closest.propagate_from(1);
  EXPECT_EQ(closest.frames()[7].parent, 6);
}

}  // namespace
}  // namespace dome
