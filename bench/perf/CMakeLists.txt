find_package(benchmark REQUIRED)
# One benchmark executable per file: bench/perf/<name>.cpp -> perf_<name>.
file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(src ${srcs})
  get_filename_component(n ${src} NAME_WE)
  add_executable(perf_${n} ${src})
  target_link_libraries(perf_${n} PRIVATE gecco::report gecco::render gecco::eval benchmark::benchmark)
  target_compile_definitions(perf_${n} PRIVATE GECCO_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    GECCO_SHARED_DIR="${CMAKE_SOURCE_DIR}/../shared")
endforeach()
