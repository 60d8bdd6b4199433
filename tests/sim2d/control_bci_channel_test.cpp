// The simulated BCI channel: error rate, delay, minimum interval, seeding.
#include <gtest/gtest.h>

#include <map>

#include "projection/core/error.h"
#include "sim2d/control/bci_channel.h"

namespace dome::sim::control {
namespace {

TEST(BciChannel, ErrorFreeAndImmediateByDefaultButRateLimited) {
  BciChannel c({0, 0, 1.0, 7});
  EXPECT_TRUE(c.intend(0, Command::kLeft));
  EXPECT_EQ(c.deliver(0), Command::kLeft);
  EXPECT_FALSE(c.deliver(0));
  EXPECT_FALSE(c.ready(0.5));
  EXPECT_FALSE(c.intend(0.5, Command::kRight));  // within the minimum interval: refused
  EXPECT_FALSE(c.deliver(10));
  EXPECT_TRUE(c.intend(1.0, Command::kRight));
  EXPECT_EQ(c.deliver(1.0), Command::kRight);
  EXPECT_EQ(c.corrupted(), 0u);
}

TEST(BciChannel, DelayHoldsCommandsBack) {
  BciChannel c({0, 0.75, 0.2, 1});
  c.intend(1.0, Command::kForward);
  c.intend(1.2, Command::kLeft);
  EXPECT_FALSE(c.deliver(1.74));
  EXPECT_EQ(c.deliver(1.75), Command::kForward);
  EXPECT_FALSE(c.deliver(1.9));
  EXPECT_EQ(c.deliver(2.0), Command::kLeft);
}

TEST(BciChannel, ErrorRateGivesOneOfTheOtherFourUniformly) {
  BciOptions o{1.0, 0, 0, 42};
  BciChannel c(o);
  std::map<Command, int> count;
  const int n = 8000;
  for (int i = 0; i < n; ++i) {
    c.intend(i, Command::kForward);
    const auto got = c.deliver(i);
    ASSERT_TRUE(got);
    ++count[*got];
  }
  EXPECT_EQ(count.count(Command::kForward), 0u);
  for (Command x : {Command::kReverse, Command::kLeft, Command::kRight, Command::kStop}) {
    EXPECT_NEAR(count[x], n / 4, 4 * std::sqrt(n * 0.25 * 0.75)) << command_name(x);  // 4 sigma
  }
  EXPECT_EQ(c.corrupted(), static_cast<size_t>(n));
}

TEST(BciChannel, ErrorRateIsTheFractionChanged) {
  BciChannel c({0.2, 0, 0, 3});
  int wrong = 0;
  const int n = 10000;
  for (int i = 0; i < n; ++i) {
    c.intend(i, Command::kLeft);
    wrong += *c.deliver(i) != Command::kLeft;
  }
  EXPECT_NEAR(wrong / double(n), 0.2, 4 * std::sqrt(0.2 * 0.8 / n));
}

TEST(BciChannel, SameSeedSameSequenceAndErrorsNestAcrossRates) {
  auto run = [](double rate, uint64_t seed) {
    BciChannel c({rate, 0, 0, seed});
    std::vector<bool> changed;
    for (int i = 0; i < 500; ++i) {
      c.intend(i, Command::kRight);
      changed.push_back(*c.deliver(i) != Command::kRight);
    }
    return changed;
  };
  EXPECT_EQ(run(0.1, 5), run(0.1, 5));
  EXPECT_NE(run(0.1, 5), run(0.1, 6));
  // Common random numbers: every command wrong at 10 % is also wrong at 20 %.
  const auto lo = run(0.1, 9), hi = run(0.2, 9);
  for (size_t i = 0; i < lo.size(); ++i) {
    if (lo[i]) {
      EXPECT_TRUE(hi[i]) << i;
    }
  }
}

TEST(BciChannel, RejectsOptionsOutOfRange) {
  EXPECT_THROW(BciChannel({1.5, 0, 0, 1}), InputError);
  EXPECT_THROW(BciChannel({-0.1, 0, 0, 1}), InputError);
  EXPECT_THROW(BciChannel({0, -1, 0, 1}), InputError);
  EXPECT_THROW(BciChannel({0, 0, std::nan(""), 1}), InputError);
  try {
    BciOptions{2, 0, 0, 1}.validate();
    FAIL() << "no error for an error rate of 2";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "error_rate");
  }
}

}  // namespace
}  // namespace dome::sim::control
