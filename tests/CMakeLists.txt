find_package(GTest REQUIRED)
include(GoogleTest)

# Tests that need ../shared open their body with GECCO_REQUIRE_SHARED() (tests/support/shared_data.hpp).
# The sources are scanned for it here: those tests get the ctest label `shared`, the others run with
# GECCO_TEST_LABEL=unshared (the macro fails there instead of skipping, so a misplaced one shows).
# A source edit re-runs this scan (CMAKE_CONFIGURE_DEPENDS).
function(gecco_discover_tests target srcs)
  set(shared_tests "")
  foreach(src ${srcs})
    set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${src})
    file(READ ${src} text)
    string(REGEX MATCHALL "TEST(_F|_P)?\\([ \t\r\n]*[A-Za-z0-9_]+,[ \t\r\n]*[A-Za-z0-9_]+[ \t\r\n]*\\)[ \t\r\n]*{[ \t\r\n]*GECCO_REQUIRE_SHARED\\(\\)"
           found "${text}")
    foreach(f ${found})
      # A value-parameterised test runs as PREFIX/Suite.Name/PARAM: every instance is shared.
      if(f MATCHES "^TEST_P")
        string(REGEX REPLACE "^TEST_P\\([ \t\r\n]*([A-Za-z0-9_]+),[ \t\r\n]*([A-Za-z0-9_]+).*$" "*/\\1.\\2/*" name "${f}")
      else()
        string(REGEX REPLACE "^TEST(_F)?\\([ \t\r\n]*([A-Za-z0-9_]+),[ \t\r\n]*([A-Za-z0-9_]+).*$" "\\2.\\3" name "${f}")
      endif()
      list(APPEND shared_tests ${name})
    endforeach()
  endforeach()
  if(shared_tests)
    list(JOIN shared_tests ":" filter)
    gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60 TEST_FILTER "${filter}"
      PROPERTIES TIMEOUT 900 LABELS shared)
    gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60 TEST_FILTER "-${filter}"
      PROPERTIES TIMEOUT 900 ENVIRONMENT GECCO_TEST_LABEL=unshared)
  else()
    gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60
      PROPERTIES TIMEOUT 900 ENVIRONMENT GECCO_TEST_LABEL=unshared)
  endif()
endfunction()

# One test executable per module: tests/<module>/*.cpp -> test_<module>.
set(GECCO_SHARED_DIR "${CMAKE_SOURCE_DIR}/../shared" CACHE PATH "The shared reference folder beside the checkout")
file(GLOB module_dirs RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(m ${module_dirs})
  if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${m})
    file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${m}/*.cpp)
    if(srcs)
      add_executable(test_${m} ${srcs})
      target_link_libraries(test_${m} PRIVATE gecco::report gecco::render gecco::eval GTest::gtest_main GTest::gmock
        nlohmann_json::nlohmann_json yaml-cpp onnx_proto protobuf::libprotobuf
        opencv_core opencv_imgproc opencv_imgcodecs opencv_videoio)
      target_compile_definitions(test_${m} PRIVATE
        GECCO_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
        GECCO_SHARED_DIR="${GECCO_SHARED_DIR}"
        GECCO_TEST_OUTPUT_DIR="${CMAKE_BINARY_DIR}/test_output"
        GECCO_BENCH_EXE="$<TARGET_FILE:gecco-bench>")
      target_include_directories(test_${m} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
      if(m STREQUAL "sim")
        # The MuJoCo backend's test reaches the module's private backend interface (src/sim/backend.hpp).
        target_include_directories(test_${m} PRIVATE ${CMAKE_SOURCE_DIR}/src)
      endif()
      add_dependencies(test_${m} gecco-bench)
      gecco_discover_tests(test_${m} "${srcs}")
    endif()
  endif()
endforeach()

# The CI regression gate: the smoke suite against the committed reference summary.
add_test(NAME SmokeSuite.NoRegressionAgainstReference
  COMMAND bash ${CMAKE_SOURCE_DIR}/scripts/smoke_gate ${CMAKE_BINARY_DIR}
  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
set_tests_properties(SmokeSuite.NoRegressionAgainstReference PROPERTIES TIMEOUT 1800
  ENVIRONMENT "GECCO_SHARED_DIR=${GECCO_SHARED_DIR}")
