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
add_executable(fuzz_recorded fuzz_recorded.cpp)
target_link_libraries(fuzz_recorded PRIVATE fqcheck::evaluation fqcheck::io fqcheck_warnings)
target_compile_definitions(fuzz_recorded PRIVATE FQCHECK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_options(fuzz_recorded PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_options(fuzz_recorded PRIVATE -fsanitize=fuzzer,address,undefined)
# The command line in-process (fqcheck::cli::run, which needs FQCHECK_CLI=ON, the default);
# fixtures from the source tree.
add_executable(fuzz_cli_args fuzz_cli_args.cpp)
target_link_libraries(fuzz_cli_args PRIVATE fqcheck::cli fqcheck_warnings)
target_compile_definitions(fuzz_cli_args PRIVATE FQCHECK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_options(fuzz_cli_args PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_options(fuzz_cli_args PRIVATE -fsanitize=fuzzer,address,undefined)
