#pragma once
// The field an options struct's validate() names when it rejects the
// options (InputError::field), or "" when it accepts them: what apps/dome
// maps to a flag.

#include <string>

#include "projection/core/error.h"

namespace dome::test {

template <class Options>
std::string rejected_field(const Options& options) {
  try {
    options.validate();
  } catch (const InputError& e) {
    return e.field();
  }
  return "";
}

}  // namespace dome::test
