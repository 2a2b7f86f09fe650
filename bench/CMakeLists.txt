# Benchmarks: plain timer programs (no Google Benchmark dependency), built with the project.
file(GLOB _benches CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(_b ${_benches})
  get_filename_component(_n ${_b} NAME_WE)
  add_executable(${_n} ${_b})
  target_link_libraries(${_n} PRIVATE fqcheck::fqcheck fqcheck_warnings)
  target_compile_definitions(${_n} PRIVATE FQCHECK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
