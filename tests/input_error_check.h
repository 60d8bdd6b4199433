#pragma once
// Checks on InputError, the one way the libraries report bad input:
// - error_of(f), expect_input_error(f): what f's InputError says;
// - the invariant every options struct keeps (Ceres's Options::IsValid): its
//   defaults are valid, and validate() rejects a bad value with an InputError
//   that names the field, not a file or a flag.

#include <gtest/gtest.h>

#include <string>

#include "projection/core/error.h"

namespace dome::test {

// what() of the InputError that `f` throws, or "" when it throws none.
template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// The InputError that `f` throws; a test failure (and an empty error) when
// it throws none.
template <class F>
InputError expect_input_error(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no InputError";
  return InputError("", 0, "", "");
}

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
