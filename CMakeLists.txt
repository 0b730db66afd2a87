cmake_minimum_required(VERSION 3.22)
project(gecco_bench VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
add_compile_options(-Wall -Wextra -Wpedantic -Wno-unused-parameter)

option(GECCO_BUILD_TESTS "Build the GoogleTest suite" ON)
option(GECCO_BUILD_BENCH "Build the Google Benchmark perf suite" ON)
# Both change how every object file is compiled, so each wants its own build directory
# (build-fuzz, build-asan); see docs/reliability_fuzzing.md.
option(GECCO_FUZZ "Build the libFuzzer targets of bench/fuzz (clang only; tests and perf off)" OFF)
option(GECCO_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)

if(GECCO_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "GECCO_FUZZ=ON needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
  endif()
  # The fuzz build exists for its fuzz targets only; gtest and perf would double its build time.
  set(GECCO_BUILD_TESTS OFF CACHE BOOL "" FORCE)
  set(GECCO_BUILD_BENCH OFF CACHE BOOL "" FORCE)
  set(GECCO_SANITIZE ON CACHE BOOL "" FORCE)
  # Coverage instrumentation for every library; only the fuzz executables link libFuzzer's main.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
if(GECCO_SANITIZE)
  # No recovery: a UBSan report is a failed test (or a fuzzer crash), not a line in a log.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(PkgConfig REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(fmt REQUIRED)
find_package(urdfdom REQUIRED)
find_package(assimp REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs dnn videoio)
find_package(CLI11 REQUIRED)
find_package(TBB REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(Threads REQUIRED)
find_package(Protobuf REQUIRED)
find_package(ONNX REQUIRED)
# SHA-256 of checkpoints and policy files (core/digest): OpenSSL's libcrypto.
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
# Debian ships Bullet built in double precision as a separate set of libraries (bullet-float64.pc).
pkg_check_modules(BULLET_DOUBLE REQUIRED IMPORTED_TARGET bullet-float64)
# The second physics engine (Debian's libmujoco-dev 2.2.2), behind src/sim's MuJoCo backend.
find_package(mujoco REQUIRED)
# Debian's mujocoTargets.cmake lists /usr/include/libqhull_r/ (a build-time dependency whose headers
# MuJoCo's public ones never include), which CMake refuses when libqhull-dev is absent: keep the
# directories that exist.
get_target_property(_mujoco_includes mujoco::mujoco INTERFACE_INCLUDE_DIRECTORIES)
set(_mujoco_existing "")
foreach(_dir ${_mujoco_includes})
  if(EXISTS ${_dir})
    list(APPEND _mujoco_existing ${_dir})
  endif()
endforeach()
set_target_properties(mujoco::mujoco PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${_mujoco_existing}")
# Mesa's offscreen OpenGL (llvmpipe): videos of trials without a GPU or a display.
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)

# The git revision is stamped into every result file so that merges can refuse foreign parts. It is
# taken at build time (cmake/revision.cmake), so a rebuild after a commit never carries a stale one.
set(GECCO_REVISION_CPP ${CMAKE_BINARY_DIR}/generated/gecco_revision.cpp)
add_custom_target(gecco_revision
  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR} -DOUT=${GECCO_REVISION_CPP} -P ${CMAKE_SOURCE_DIR}/cmake/revision.cmake
  BYPRODUCTS ${GECCO_REVISION_CPP}
  COMMENT "git revision")

# One library per module: sources are globbed so that modules can grow without touching this file.
function(gecco_module name)
  cmake_parse_arguments(M "" "" "PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  file(GLOB_RECURSE srcs CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/${name}/*.cpp)
  if(NOT srcs)
    # A module still being written: headers only.
    add_library(gecco_${name} INTERFACE)
    add_library(gecco::${name} ALIAS gecco_${name})
    target_include_directories(gecco_${name} INTERFACE ${CMAKE_SOURCE_DIR}/include)
    target_link_libraries(gecco_${name} INTERFACE ${M_PUBLIC_DEPS})
    return()
  endif()
  add_library(gecco_${name} STATIC ${srcs})
  add_library(gecco::${name} ALIAS gecco_${name})
  target_include_directories(gecco_${name} PUBLIC ${CMAKE_SOURCE_DIR}/include)
  target_link_libraries(gecco_${name} PUBLIC ${M_PUBLIC_DEPS} PRIVATE ${M_PRIVATE_DEPS})
endfunction()

gecco_module(core    PUBLIC_DEPS Eigen3::Eigen fmt::fmt PRIVATE_DEPS yaml-cpp nlohmann_json::nlohmann_json OpenSSL::Crypto)
gecco_module(robot   PUBLIC_DEPS gecco::core PRIVATE_DEPS urdfdom::urdfdom_model assimp::assimp)
gecco_module(terrain PUBLIC_DEPS gecco::core PRIVATE_DEPS assimp::assimp opencv_core opencv_imgproc opencv_imgcodecs)
gecco_module(sim     PUBLIC_DEPS gecco::core gecco::robot gecco::terrain PRIVATE_DEPS PkgConfig::BULLET_DOUBLE mujoco::mujoco onnx_proto protobuf::libprotobuf)
gecco_module(plan    PUBLIC_DEPS gecco::core gecco::terrain gecco::robot PRIVATE_DEPS nlohmann_json::nlohmann_json yaml-cpp opencv_core opencv_imgproc opencv_imgcodecs)
gecco_module(policy  PUBLIC_DEPS gecco::core gecco::robot gecco::plan PRIVATE_DEPS opencv_core opencv_dnn yaml-cpp onnx_proto protobuf::libprotobuf nlohmann_json::nlohmann_json)
gecco_module(eval    PUBLIC_DEPS gecco::core gecco::robot gecco::terrain gecco::sim gecco::plan gecco::policy PRIVATE_DEPS TBB::tbb Threads::Threads nlohmann_json::nlohmann_json yaml-cpp)
gecco_module(render  PUBLIC_DEPS gecco::core gecco::robot gecco::terrain gecco::plan gecco::eval PRIVATE_DEPS PkgConfig::OSMESA assimp::assimp opencv_core opencv_imgproc opencv_imgcodecs)
gecco_module(report  PUBLIC_DEPS gecco::core gecco::eval PRIVATE_DEPS nlohmann_json::nlohmann_json opencv_core opencv_imgproc opencv_imgcodecs)
# The report's page templates (src/report/templates) are compiled into the binary.
file(GLOB GECCO_REPORT_TEMPLATES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/report/templates/*)
set(GECCO_TEMPLATES_CPP ${CMAKE_BINARY_DIR}/generated/report_templates.cpp)
add_custom_command(OUTPUT ${GECCO_TEMPLATES_CPP}
  COMMAND ${CMAKE_COMMAND} -DDIR=${CMAKE_SOURCE_DIR}/src/report/templates -DOUT=${GECCO_TEMPLATES_CPP}
          -P ${CMAKE_SOURCE_DIR}/cmake/embed_templates.cmake
  DEPENDS ${GECCO_REPORT_TEMPLATES} ${CMAKE_SOURCE_DIR}/cmake/embed_templates.cmake
  COMMENT "report templates")
target_sources(gecco_report PRIVATE ${GECCO_TEMPLATES_CPP})
target_sources(gecco_core PRIVATE ${GECCO_REVISION_CPP})
add_dependencies(gecco_core gecco_revision)
target_compile_definitions(gecco_core PRIVATE GECCO_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

file(GLOB_RECURSE app_srcs CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/app/*.cpp)
add_executable(gecco-bench ${app_srcs})
target_link_libraries(gecco-bench PRIVATE gecco::report gecco::render gecco::eval CLI11::CLI11 nlohmann_json::nlohmann_json)

# The Python module (python/, docs/python.md): on where Debian's python3-dev and pybind11-dev are
# found; off in the fuzz and sanitizer builds, whose runtimes a stock interpreter does not load.
# Debian's interpreter by default: its python3-numpy, -pytest, -pandas and -torch are what the module
# and its tests use (an interpreter of pyenv or conda earlier on PATH has none of them).
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python 3 COMPONENTS Interpreter Development.Module QUIET)
find_package(pybind11 CONFIG QUIET)
set(GECCO_PYTHON_DEFAULT OFF)
if(Python_FOUND AND pybind11_FOUND AND NOT GECCO_FUZZ AND NOT GECCO_SANITIZE)
  set(GECCO_PYTHON_DEFAULT ON)
endif()
option(GECCO_BUILD_PYTHON "Build the gecco_bench Python module (needs python3-dev, pybind11-dev)" ${GECCO_PYTHON_DEFAULT})

if(GECCO_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(GECCO_BUILD_PYTHON)
  if(NOT pybind11_FOUND)
    message(FATAL_ERROR "GECCO_BUILD_PYTHON=ON needs pybind11 (apt-get install pybind11-dev python3-dev)")
  endif()
  add_subdirectory(python)
endif()
if(GECCO_BUILD_BENCH)
  add_subdirectory(bench/perf)
endif()
if(GECCO_FUZZ OR GECCO_BUILD_TESTS)
  # GECCO_FUZZ: the libFuzzer executables; tests: their regression inputs as plain ctest tests.
  add_subdirectory(bench/fuzz)
endif()
