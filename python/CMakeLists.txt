# gecco_bench: the Python extension over the same static libraries as the CLI. The package folder
# is assembled in the build tree (build/python/gecco_bench), so PYTHONPATH=build/python imports it
# without installing; python/setup.py packages the same folder for pip.
# NO_EXTRAS: no link-time optimisation (minutes of serial LTRANS on 2 cores for a thin wrapper).
pybind11_add_module(gecco_bench_core MODULE NO_EXTRAS src/module.cpp)
set_target_properties(gecco_bench_core PROPERTIES
  OUTPUT_NAME _core
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python/gecco_bench)
target_link_libraries(gecco_bench_core PRIVATE gecco::report gecco::eval gecco::policy)

set(GECCO_PY_FILES __init__.py __init__.pyi py.typed)
foreach(f ${GECCO_PY_FILES})
  add_custom_command(TARGET gecco_bench_core POST_BUILD
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/gecco_bench/${f}
            ${CMAKE_BINARY_DIR}/python/gecco_bench/${f})
endforeach()
# A pure-Python edit must reach the build tree without a C++ change: a target that always copies.
add_custom_target(gecco_bench_python ALL
  COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_BINARY_DIR}/python/gecco_bench
  COMMAND ${CMAKE_COMMAND} -E copy_if_different
          ${CMAKE_CURRENT_SOURCE_DIR}/gecco_bench/__init__.py ${CMAKE_CURRENT_SOURCE_DIR}/gecco_bench/__init__.pyi
          ${CMAKE_CURRENT_SOURCE_DIR}/gecco_bench/py.typed ${CMAKE_BINARY_DIR}/python/gecco_bench/
  DEPENDS gecco_bench_core)

if(GECCO_BUILD_TESTS)
  # pytest exits 5 when it collects no tests (a filter that matches nothing): that is a failure here,
  # as a test that cannot fail is a defect; every other non-zero code fails too, except 77, which
  # conftest.py returns when ../shared is absent and every test skipped (ctest: "skipped").
  add_test(NAME python.pytest
    COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python.pytest PROPERTIES
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;GECCO_SHARED_DIR=${GECCO_SHARED_DIR};GECCO_BENCH_EXE=$<TARGET_FILE:gecco-bench>;GECCO_TEST_OUTPUT_DIR=${CMAKE_BINARY_DIR}/test_output/python"
    WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
    TIMEOUT 1800
    SKIP_RETURN_CODE 77
    LABELS "python;shared")
  # The example runs as its README says, cut to two iterations (77: no torch here, skipped).
  add_test(NAME python.example_eval_during_training
    COMMAND sh -c "${Python_EXECUTABLE} -c 'import torch' 2>/dev/null || exit 77; exec ${Python_EXECUTABLE} examples/eval_during_training.py --iterations 2 --every 1 --trials 1 --seeds 1 --threads 2")
  set_tests_properties(python.example_eval_during_training PROPERTIES
    PASS_REGULAR_EXPRESSION "iteration 2: 2 trials in [0-9.]+ s.*[|] slope_down [|]"
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;GECCO_SHARED_DIR=${GECCO_SHARED_DIR}"
    WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
    TIMEOUT 600
    SKIP_RETURN_CODE 77
    LABELS "python;shared")
endif()
