#pragma once
// A simulated brain-computer interface between an intended command and the
// discrete controller (after Quek et al. 2011; thesis section 5.4.1 asks for
// it): each command is
//   - accepted only if min_interval_s has passed since the last accepted one
//     (a BCI decodes a few commands a minute, not a stream);
//   - with probability error_rate replaced by one of the other four, chosen
//     uniformly;
//   - delivered delay_s after it was intended.
// Seeded: the same seed and the same intentions give the same deliveries.

#include <cstdint>
#include <deque>
#include <optional>
#include <random>

#include "sim2d/control/command.h"

namespace dome::sim::control {

struct BciOptions {
  double error_rate = 0;      // in [0, 1]
  double delay_s = 0;         // >= 0
  double min_interval_s = 1;  // >= 0
  uint64_t seed = 1;

  void validate() const;  // throws InputError naming the field out of range
};

class BciChannel {
 public:
  explicit BciChannel(const BciOptions& options = {});

  // True when a command intended at time t would be accepted.
  bool ready(double t) const;
  // Offers the intended command; false (and nothing queued) when not ready.
  bool intend(double t, Command intended);
  // The next command due by time t, if any (call until nullopt).
  std::optional<Command> deliver(double t);

  size_t intended() const { return intended_; }
  size_t corrupted() const { return corrupted_; }
  const BciOptions& options() const { return options_; }

 private:
  struct Pending {
    double due;
    Command command;
  };
  BciOptions options_;
  std::mt19937_64 rng_;
  std::deque<Pending> queue_;
  double last_accepted_ = -1e300;
  size_t intended_ = 0, corrupted_ = 0;
};

}  // namespace dome::sim::control
