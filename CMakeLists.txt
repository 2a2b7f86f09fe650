cmake_minimum_required(VERSION 3.20)
project(fqcheck VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Lateral-directional flying-qualities compliance checker (MIL-F-8785A/C)")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(FQCHECK_WERROR "Treat warnings as errors" ON)
option(FQCHECK_FUZZ "Build libFuzzer targets (needs clang)" OFF)

find_package(Eigen3 3.4 REQUIRED CONFIG)
find_package(boost_headers 1.74 REQUIRED CONFIG)
find_package(fmt REQUIRED CONFIG)
find_package(tomlplusplus REQUIRED CONFIG)
find_package(CLI11 REQUIRED CONFIG)
find_package(nlohmann_json 3.10 REQUIRED CONFIG)

add_library(fqcheck_warnings INTERFACE)
target_compile_options(fqcheck_warnings INTERFACE -Wall -Wextra -Wpedantic
                       $<$<BOOL:${FQCHECK_WERROR}>:-Werror>
                       # GCC 12 false positive on std::string concatenation at -O3
                       # (GCC bug 105329): not a defect of this code.
                       $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>)

# One static library per architectural area: src/<area>/*.cpp, public headers in
# include/fqcheck/<area>/. Areas only see the areas they name as dependencies.
function(fqcheck_area name)
  cmake_parse_arguments(A "" "" "DEPS" ${ARGN})
  file(GLOB_RECURSE _src CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/${name}/*.cpp)
  add_library(fqcheck_${name} STATIC ${_src})
  add_library(fqcheck::${name} ALIAS fqcheck_${name})
  target_include_directories(fqcheck_${name} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>)
  target_link_libraries(fqcheck_${name} PUBLIC ${A_DEPS} PRIVATE fqcheck_warnings)
endfunction()

fqcheck_area(core     DEPS fmt::fmt)
fqcheck_area(model    DEPS fqcheck::core Eigen3::Eigen)
fqcheck_area(control  DEPS fqcheck::model Eigen3::Eigen)
fqcheck_area(modal    DEPS fqcheck::model Eigen3::Eigen)
fqcheck_area(sim      DEPS fqcheck::model fqcheck::control Boost::headers Eigen3::Eigen)
fqcheck_area(measure  DEPS fqcheck::core Eigen3::Eigen)
fqcheck_area(criteria DEPS fqcheck::measure fqcheck::io tomlplusplus::tomlplusplus)
fqcheck_area(io       DEPS fqcheck::sim fqcheck::measure tomlplusplus::tomlplusplus)
fqcheck_area(flighttest DEPS fqcheck::measure fqcheck::io)
fqcheck_area(evaluation DEPS fqcheck::io fqcheck::flighttest fqcheck::modal fqcheck::measure
                             fqcheck::criteria)
fqcheck_area(report   DEPS fqcheck::evaluation nlohmann_json::nlohmann_json)
fqcheck_area(cli      DEPS fqcheck::report CLI11::CLI11)

add_library(fqcheck_all INTERFACE)
target_link_libraries(fqcheck_all INTERFACE fqcheck::cli fqcheck::report fqcheck::evaluation fqcheck::flighttest fqcheck::io
  fqcheck::sim fqcheck::modal fqcheck::measure fqcheck::criteria fqcheck::model
  fqcheck::control fqcheck::core)
add_library(fqcheck::fqcheck ALIAS fqcheck_all)

add_executable(fqcheck app/main.cpp)
target_link_libraries(fqcheck PRIVATE fqcheck::fqcheck fqcheck_warnings)
target_compile_definitions(fqcheck_cli PRIVATE FQCHECK_VERSION="${PROJECT_VERSION}")

if(PROJECT_IS_TOP_LEVEL)
  include(CTest)
  if(BUILD_TESTING)
    add_subdirectory(tests)
  endif()
  add_subdirectory(bench)
endif()

if(FQCHECK_FUZZ)
  add_subdirectory(fuzz)
endif()
