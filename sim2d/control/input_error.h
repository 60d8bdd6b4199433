#pragma once
// Bad input met by the controllers, the protocol and the study runner is
// sim2d's own InputError (sim2d/error.h): file (or flag), line, field,
// message. apps/ turns it into one line and exit code 2.

#include "sim2d/error.h"

namespace dome::sim::control {
using dome::sim::InputError;
}  // namespace dome::sim::control
