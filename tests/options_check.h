#pragma once
// The invariant every options struct keeps (Ceres's Options::IsValid): its
// defaults are valid, and validate() rejects a bad value with an InputError
// that names the field, not a file or a flag.

#include <gtest/gtest.h>

#include <string>

#include "projection/core/error.h"

namespace dome::test {

// The field validate() names when it rejects `options`, or "" when it
// accepts them.
template <class Options>
std::string rejected_field(const Options& options) {
  try {
    options.validate();
  } catch (const InputError& e) {
    return e.field();
  }
  return "";
}

template <class Options>
void expect_defaults_valid() {
  EXPECT_NO_THROW(Options{}.validate());
}

// Options with `spoil` applied must fail naming `field`.
template <class Options, class Spoil>
void expect_rejects(Spoil spoil, const std::string& field) {
  Options o;
  spoil(o);
  try {
    o.validate();
    ADD_FAILURE() << "no error for a bad " << field;
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), field) << e.what();
    EXPECT_TRUE(e.file().empty()) << e.what();
  }
}

}  // namespace dome::test
