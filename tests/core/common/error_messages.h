// Helpers for the tests of error messages (every topic): the message of the animkit::Error a call
// throws, and the expectation that a call throws one naming every given part. Header-only.
#pragma once

#include <functional>
#include <initializer_list>
#include <string>

#include <gtest/gtest.h>

#include "common/error.h"

namespace animkit::test {

/// The message of the animkit::Error that `f` throws; "(no animkit::Error thrown)" when it throws
/// none (a text that no expected message part is a piece of).
inline std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "(no animkit::Error thrown)";
}

/// Runs `body`, expects an animkit::Error whose message contains every one of `parts`.
template <typename Body>
void expect_error(Body&& body, std::initializer_list<std::string> parts) {
  try {
    body();
    ADD_FAILURE() << "expected animkit::Error";
  } catch (const Error& e) {
    const std::string message = e.what();
    for (const std::string& part : parts)
      EXPECT_NE(message.find(part), std::string::npos) << "message '" << message << "' lacks '" << part << "'";
  }
}

}  // namespace animkit::test
