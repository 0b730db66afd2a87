#pragma once
// Tests that read ../shared (the checkpoints, the LSTM actuator network, the official URDF) open
// their body with GECCO_REQUIRE_SHARED(): without the folder they skip with the reason instead of
// failing on a missing file. tests/CMakeLists.txt finds the macro at the start of a TEST / TEST_F
// body and gives those tests the ctest label `shared` (`ctest -LE shared` runs the rest).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

namespace gecco::testing {

/// Empty when the shared folder the tests were built against exists, else why a test cannot run.
inline std::string sharedDataMissing() {
  const std::filesystem::path dir = GECCO_SHARED_DIR;
  std::error_code ec;
  if (std::filesystem::is_directory(dir, ec)) return {};
  return "needs the shared reference data, absent at " + dir.string() +
         " (clone it beside the checkout as ../shared or configure -DGECCO_SHARED_DIR=...)";
}

/// ctest sets GECCO_TEST_LABEL=unshared on the tests it did not label `shared`: one of those reaching
/// GECCO_REQUIRE_SHARED() means the macro is not where the CMake scan looks for it.
inline bool labelledUnshared() {
  const char* l = std::getenv("GECCO_TEST_LABEL");
  return l && std::string(l) == "unshared";
}

}  // namespace gecco::testing

#define GECCO_REQUIRE_SHARED()                                                                        \
  do {                                                                                                \
    const std::string gecco_shared_missing_ = ::gecco::testing::sharedDataMissing();                  \
    if (!gecco_shared_missing_.empty()) {                                                             \
      if (::gecco::testing::labelledUnshared())                                                       \
        FAIL() << gecco_shared_missing_                                                               \
               << "; GECCO_REQUIRE_SHARED() must be the first statement of the TEST body for "        \
                  "tests/CMakeLists.txt to label the test `shared`";                                  \
      GTEST_SKIP() << gecco_shared_missing_;                                                          \
    }                                                                                                 \
  } while (0)
