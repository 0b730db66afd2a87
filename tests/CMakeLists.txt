find_package(GTest REQUIRED)
include(GoogleTest)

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
      add_dependencies(test_${m} gecco-bench)
      gtest_discover_tests(test_${m} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)
    endif()
  endif()
endforeach()

# The CI regression gate: the smoke suite against the committed reference summary.
add_test(NAME SmokeSuite.NoRegressionAgainstReference
  COMMAND bash ${CMAKE_SOURCE_DIR}/scripts/smoke_gate ${CMAKE_BINARY_DIR}
  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
set_tests_properties(SmokeSuite.NoRegressionAgainstReference PROPERTIES TIMEOUT 1800
  ENVIRONMENT "GECCO_SHARED_DIR=${GECCO_SHARED_DIR}")
