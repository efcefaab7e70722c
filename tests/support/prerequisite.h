#pragma once
// A test whose prerequisite outside the build is missing (Chromium, Node.js,
// tools/js or tools/web's npm packages) skips and says why, except where the
// environment variable CI is set: there the project's own scripts installed
// everything (tools/run-tests.sh), so a missing prerequisite is a failure
// of the set-up, not a reason to pass without checking anything.
#include <gtest/gtest.h>

#include <cstdlib>

#define HIL_REQUIRE_PREREQUISITE(ok, why)                                                                  \
  do {                                                                                                    \
    if (!(ok)) {                                                                                          \
      if (std::getenv("CI") != nullptr) FAIL() << "CI is set, so this is not skipped: " << (why);      \
      GTEST_SKIP() << (why);                                                                              \
    }                                                                                                     \
  } while (0)
