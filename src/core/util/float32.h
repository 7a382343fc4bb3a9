// Rounding a double to float32, as environments whose reference keeps a numpy float32 state
// must (MO-Gymnasium's continuous Mountain Car).
#pragma once

namespace mofb::core {

// x rounded to the nearest float32, returned as a double. Out of line on purpose: GCC 12.2
// (Debian 12's compiler) at -O2 turns two adjacent `double d = float(x)` round trips into a
// plain copy of the doubles (its SLP vectoriser drops the narrowing; tests/c/test_continuous_env
// caught it), and a call it cannot see through keeps the rounding.
double round_to_float32(double x);

}  // namespace mofb::core
