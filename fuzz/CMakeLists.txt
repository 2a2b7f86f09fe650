# libFuzzer targets (FQCHECK_FUZZ=ON, clang only). Build and run them with fuzz/run.sh, which
# configures the whole project in build-fuzz with clang++ and instruments every library with
# -fsanitize=fuzzer-no-link,address,undefined; the targets themselves link libFuzzer's main.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "FQCHECK_FUZZ=ON needs clang (configure with -DCMAKE_CXX_COMPILER=clang++)")
endif()
foreach(_t fuzz_csv fuzz_trace_description)
  add_executable(${_t} ${_t}.cpp)
  target_link_libraries(${_t} PRIVATE fqcheck::io fqcheck::core fqcheck_warnings)
  target_compile_options(${_t} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(${_t} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()
add_executable(fuzz_case_criteria fuzz_case_criteria.cpp)
target_link_libraries(fuzz_case_criteria PRIVATE fqcheck::io fqcheck::criteria fqcheck_warnings)
target_compile_options(fuzz_case_criteria PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_options(fuzz_case_criteria PRIVATE -fsanitize=fuzzer,address,undefined)
