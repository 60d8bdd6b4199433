#include "sim2d/control/bci_channel.h"

#include <cmath>

#include "projection/core/error.h"

namespace dome::sim::control {

void BciOptions::validate() const {
  const BciOptions& o = *this;
  if (!(o.error_rate >= 0 && o.error_rate <= 1)) {
    throw InputError("", 0, "error_rate", "must be in [0, 1], got " + std::to_string(o.error_rate));
  }
  if (!(o.delay_s >= 0) || !std::isfinite(o.delay_s)) {
    throw InputError("", 0, "delay_s", "must be a finite number >= 0, got " + std::to_string(o.delay_s));
  }
  if (!(o.min_interval_s >= 0) || !std::isfinite(o.min_interval_s)) {
    throw InputError("", 0, "min_interval_s",
                     "must be a finite number >= 0, got " + std::to_string(o.min_interval_s));
  }
}

BciChannel::BciChannel(const BciOptions& options) : options_(options), rng_(options.seed) {
  options_.validate();
}

bool BciChannel::ready(double t) const { return t - last_accepted_ >= options_.min_interval_s - 1e-12; }

bool BciChannel::intend(double t, Command intended) {
  if (!ready(t)) return false;
  last_accepted_ = t;
  ++intended_;
  Command sent = intended;
  // Draw both numbers every time, so that the error rate changes which
  // commands go wrong but not the random stream of later commands.
  const double u = std::uniform_real_distribution<double>(0, 1)(rng_);
  const int k = std::uniform_int_distribution<int>(0, 3)(rng_);
  if (u < options_.error_rate) {
    int index = 0;
    for (size_t i = 0; i < kAllCommands.size(); ++i) {
      if (kAllCommands[i] == intended) index = static_cast<int>(i);
    }
    sent = kAllCommands[static_cast<size_t>((index + 1 + k) % 5)];  // one of the other four
    ++corrupted_;
  }
  queue_.push_back({t + options_.delay_s, sent});
  return true;
}

std::optional<Command> BciChannel::deliver(double t) {
  if (queue_.empty() || queue_.front().due > t + 1e-12) return std::nullopt;
  const Command c = queue_.front().command;
  queue_.pop_front();
  return c;
}

}  // namespace dome::sim::control
