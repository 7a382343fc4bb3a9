// Test helpers for code that reports failures with mofb::core::Error.
#pragma once

#include <gtest/gtest.h>

#include <string>

#include "core/util/error.h"

namespace mofb::core {

// Runs `call`, which must throw Error of `kind`; returns the error's message ("" and a test
// failure when nothing or something else is thrown).
template <typename Call>
std::string error_message(ErrorKind kind, Call&& call) {
  try {
    call();
  } catch (const Error& error) {
    EXPECT_EQ(error.kind(), kind) << error.what();
    return error.what();
  }
  ADD_FAILURE() << "expected an Error";
  return "";
}

// The same, for tests that only check the kind.
template <typename Call>
void expect_error(ErrorKind kind, Call&& call) {
  error_message(kind, std::forward<Call>(call));
}

}  // namespace mofb::core
