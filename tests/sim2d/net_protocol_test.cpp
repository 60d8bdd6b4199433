// The SPEC §10 line protocol: parsing client lines and formatting replies.
#include <gtest/gtest.h>

#include "sim2d/net/protocol.h"

namespace dome::sim::net {
namespace {

std::string reason_of(const std::string& line) {
  std::string reason;
  EXPECT_FALSE(parse_message(line, &reason)) << line;
  return reason;
}

TEST(Protocol, ParsesDrive) {
  std::string reason;
  const auto m = parse_message("DRIVE {Left 0.5} {Right -1}", &reason);
  ASSERT_TRUE(m) << reason;
  EXPECT_EQ(m->kind, ClientMessage::Kind::kDrive);
  EXPECT_DOUBLE_EQ(m->left, 0.5);
  EXPECT_DOUBLE_EQ(m->right, -1);
  // Field order and extra spaces do not matter; unknown fields are ignored (USARSim sends extras).
  const auto n = parse_message("  DRIVE  { Right 0.25 }{Left +1} {Light true}\r", &reason);
  ASSERT_TRUE(n) << reason;
  EXPECT_DOUBLE_EQ(n->left, 1);
  EXPECT_DOUBLE_EQ(n->right, 0.25);
}

TEST(Protocol, ParsesCmdAndReset) {
  std::string reason;
  const auto c = parse_message("CMD {Name LEFT}", &reason);
  ASSERT_TRUE(c);
  EXPECT_EQ(c->kind, ClientMessage::Kind::kCommand);
  EXPECT_EQ(c->command, control::Command::kLeft);
  const auto r = parse_message("RESET {Start north}", &reason);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->kind, ClientMessage::Kind::kReset);
  EXPECT_EQ(r->start, "north");
  const auto d = parse_message("RESET", &reason);
  ASSERT_TRUE(d);
  EXPECT_EQ(d->start, "");
}

TEST(Protocol, BadLinesHaveReasons) {
  // (line, what its reason must say)
  const std::pair<const char*, const char*> cases[] = {
      {"DRIVE {Left 2} {Right 0}", "outside [-1, 1]"},
      {"DRIVE {Left abc} {Right 0}", "Left: expected a number"},
      {"DRIVE {Left nan} {Right 0}", "Left"},
      {"DRIVE {Left 0}", "missing {Right"},
      {"DRIVE {Left 0} {Right 0", "unclosed"},
      {"DRIVE Left 0", "expected '{'"},
      {"CMD {Name JUMP}", "unknown command 'JUMP'"},
      {"CMD {Name F}", "unknown command"},
      {"CMD", "missing {Name"},
      {"FLY {Up 1}", "unknown message 'FLY'"},
      {"", "empty line"},
      {"DRIVE {} {Left 0}", "empty field"},
  };
  for (const auto& [line, reason] : cases) EXPECT_NE(reason_of(line).find(reason), std::string::npos) << line;
}

TEST(Protocol, FormatsServerMessages) {
  EXPECT_EQ(
      format_sen(1.5, 2, -0.25, 3.125),
      "SEN {Time 1.5} {Type GroundTruth} {Name GroundTruth} {Location 2,-0.25,0} {Orientation 0,0,3.125}\n");
  EXPECT_EQ(format_touch(2, 1, 0.5, "wall3"), "TOUCH {Time 2} {Location 1,0.5} {Object wall3}\n");
  EXPECT_EQ(format_sta(0.1, "q1", 40, 60), "STA {Time 0.1} {State q1} {Control 40,60}\n");
  EXPECT_EQ(format_err("bad {thing}\n"), "ERR {Reason bad  thing  }\n");
  std::string s;
  append_number(&s, -0.0);
  EXPECT_EQ(s, "0");
}

TEST(Protocol, FormattedNumbersRoundTrip) {
  const double v = 0.1 + 0.2;
  const std::string line = format_sen(v, 0, 0, 0);
  const size_t b = line.find("Time ") + 5;
  EXPECT_EQ(std::stod(line.substr(b, line.find('}') - b)), v);
}

}  // namespace
}  // namespace dome::sim::net
