cmake_minimum_required(VERSION 3.21)  # PROJECT_IS_TOP_LEVEL
project(fqcheck VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Lateral-directional flying-qualities compliance checker (MIL-F-8785A/C)")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
# A parent project (add_subdirectory, FetchContent) chooses its own build type.
if(PROJECT_IS_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Developer options (warnings, -Werror, tests, benchmarks) default to on only when fqcheck is
# the top-level project, as fmt does: a parent project gets the libraries and nothing else.
option(FQCHECK_WARNINGS "Compile fqcheck with -Wall -Wextra -Wpedantic" ${PROJECT_IS_TOP_LEVEL})
option(FQCHECK_WERROR "Treat warnings as errors (with FQCHECK_WARNINGS)" ${PROJECT_IS_TOP_LEVEL})
option(FQCHECK_TESTS "Build the test suite (needs Catch2 v2 or v3; BUILD_TESTING=OFF also skips it)"
       ${PROJECT_IS_TOP_LEVEL})
option(FQCHECK_BENCH "Build the timer programs of bench/" ${PROJECT_IS_TOP_LEVEL})
option(FQCHECK_FUZZ "Build libFuzzer targets (needs clang)" OFF)
option(FQCHECK_CLI "Build the fqcheck program and fqcheck::cli (needs CLI11)" ON)
option(FQCHECK_INSTALL "Generate the install rules and the CMake and pkg-config packages" ON)

include(GNUInstallDirs)

find_package(Eigen3 3.4 REQUIRED CONFIG)
find_package(boost_headers 1.74 REQUIRED CONFIG)
find_package(fmt REQUIRED CONFIG)
find_package(tomlplusplus REQUIRED CONFIG)
find_package(nlohmann_json 3.10 REQUIRED CONFIG)
if(FQCHECK_CLI)
  find_package(CLI11 REQUIRED CONFIG)
endif()

# Warnings for fqcheck's own code only: linked PRIVATE and as BUILD_INTERFACE, so that it is
# neither propagated to nor exported for consumers.
add_library(fqcheck_warnings INTERFACE)
if(FQCHECK_WARNINGS)
  target_compile_options(fqcheck_warnings INTERFACE -Wall -Wextra -Wpedantic
                         $<$<BOOL:${FQCHECK_WERROR}>:-Werror>
                         # GCC 12 false positive on std::string concatenation at -O3
                         # (GCC bug 105329): not a defect of this code.
                         $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>)
endif()

# One static library per architectural area: src/<area>/*.cpp, public headers in
# include/fqcheck/<area>/. Areas only see the areas they name as dependencies.
# Target fqcheck_<area>, alias and exported name fqcheck::<area>.
function(fqcheck_area name)
  cmake_parse_arguments(A "" "" "DEPS" ${ARGN})
  file(GLOB_RECURSE _src CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/${name}/*.cpp)
  add_library(fqcheck_${name} STATIC ${_src})
  add_library(fqcheck::${name} ALIAS fqcheck_${name})
  set_target_properties(fqcheck_${name} PROPERTIES EXPORT_NAME ${name})
  target_compile_features(fqcheck_${name} PUBLIC cxx_std_20)
  target_include_directories(fqcheck_${name} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(fqcheck_${name} PUBLIC ${A_DEPS}
                        PRIVATE $<BUILD_INTERFACE:fqcheck_warnings>)
endfunction()

fqcheck_area(core     DEPS  fmt::fmt)
fqcheck_area(model    DEPS fqcheck::core Eigen3::Eigen)
fqcheck_area(control  DEPS fqcheck::model Eigen3::Eigen)
fqcheck_area(modal    DEPS fqcheck::core fqcheck::model Eigen3::Eigen)
fqcheck_area(sim      DEPS fqcheck::control fqcheck::core Boost::headers Eigen3::Eigen)
fqcheck_area(measure  DEPS fqcheck::core Eigen3::Eigen)
fqcheck_area(criteria DEPS fqcheck::core fqcheck::io fqcheck::measure tomlplusplus::tomlplusplus)
fqcheck_area(io       DEPS fqcheck::control fqcheck::core fqcheck::measure fqcheck::model tomlplusplus::tomlplusplus)
fqcheck_area(flighttest DEPS fqcheck::core fqcheck::io fqcheck::model Eigen3::Eigen)
fqcheck_area(evaluation DEPS fqcheck::core fqcheck::criteria fqcheck::flighttest fqcheck::io fqcheck::measure fqcheck::modal fqcheck::sim)
fqcheck_area(report   DEPS fqcheck::core fqcheck::criteria fqcheck::evaluation fqcheck::io fqcheck::measure fqcheck::modal nlohmann_json::nlohmann_json)
if(FQCHECK_CLI)
  fqcheck_area(cli      DEPS fqcheck::core fqcheck::criteria fqcheck::evaluation fqcheck::io fqcheck::modal fqcheck::report fqcheck::sim CLI11::CLI11)
  target_compile_definitions(fqcheck_cli PRIVATE FQCHECK_VERSION="${PROJECT_VERSION}")
endif()

# Where criteria/locate.hpp finds criteria and cases by name (docs/packaging.md): the source
# tree for programs run from this build tree, the installed share/fqcheck otherwise.
file(RELATIVE_PATH _fqcheck_bin_to_data ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_DATADIR})
set_property(SOURCE src/criteria/locate.cpp APPEND PROPERTY COMPILE_DEFINITIONS
  FQCHECK_SOURCE_DATA_DIR="${PROJECT_SOURCE_DIR}"
  FQCHECK_BUILD_DIR="${CMAKE_BINARY_DIR}"
  FQCHECK_INSTALL_DATADIR="${CMAKE_INSTALL_FULL_DATADIR}"
  FQCHECK_BINDIR_TO_DATADIR="${_fqcheck_bin_to_data}")

# fqcheck::fqcheck: every library except the command line (which needs CLI11). In dependency
# order (each after the areas it depends on): reversed, it is the static link order.
set(FQCHECK_LIBRARIES core model control modal sim measure io criteria flighttest evaluation
    report)
add_library(fqcheck_all INTERFACE)
foreach(_a IN LISTS FQCHECK_LIBRARIES)
  target_link_libraries(fqcheck_all INTERFACE fqcheck::${_a})
endforeach()
set_target_properties(fqcheck_all PROPERTIES EXPORT_NAME fqcheck)
add_library(fqcheck::fqcheck ALIAS fqcheck_all)

if(FQCHECK_CLI)
  add_executable(fqcheck app/main.cpp)
  target_link_libraries(fqcheck PRIVATE fqcheck::cli fqcheck_warnings)
  # fqcheck(1), generated from the program's own help by help2man (scripts/make-man.sh), so
  # that it cannot drift from the options; checked by a CTest (scripts/check-man.sh).
  find_program(FQCHECK_HELP2MAN help2man)
  if(FQCHECK_HELP2MAN)
    add_custom_command(OUTPUT ${PROJECT_BINARY_DIR}/fqcheck.1
      COMMAND ${PROJECT_SOURCE_DIR}/scripts/make-man.sh $<TARGET_FILE:fqcheck>
              ${PROJECT_BINARY_DIR}/fqcheck.1
      DEPENDS fqcheck ${PROJECT_SOURCE_DIR}/scripts/make-man.sh
      COMMENT "Generating the fqcheck(1) man page" VERBATIM)
    add_custom_target(fqcheck_man ALL DEPENDS ${PROJECT_BINARY_DIR}/fqcheck.1)
  else()
    message(STATUS "fqcheck: help2man not found, no man page (apt-get install help2man)")
  endif()
endif()

if(FQCHECK_INSTALL)
  include(CMakePackageConfigHelpers)
  set(FQCHECK_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/fqcheck CACHE STRING
      "Installation directory of fqcheck's CMake package, relative to the prefix")
  set(FQCHECK_PKGCONFIG_DIR ${CMAKE_INSTALL_LIBDIR}/pkgconfig CACHE STRING
      "Installation directory of fqcheck.pc, relative to the prefix")

  list(TRANSFORM FQCHECK_LIBRARIES PREPEND fqcheck_ OUTPUT_VARIABLE _libs)
  install(TARGETS ${_libs} fqcheck_all EXPORT fqcheckTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(EXPORT fqcheckTargets NAMESPACE fqcheck:: DESTINATION ${FQCHECK_CMAKE_DIR})
  # Public headers. include/fqcheck/io/internal/ is the io area's private TOML helper (its
  # declarations are toml++ types and change without notice); no public header includes it,
  # so it is not installed (tests/consumer compiles every installed header to keep it so).
  set(_exclude PATTERN internal EXCLUDE)
  if(NOT FQCHECK_CLI)
    list(APPEND _exclude PATTERN cli EXCLUDE)
  endif()
  install(DIRECTORY include/fqcheck DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
          FILES_MATCHING PATTERN "*.hpp" ${_exclude})
  if(FQCHECK_CLI)
    install(TARGETS fqcheck_cli EXPORT fqcheckCliTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
    install(EXPORT fqcheckCliTargets NAMESPACE fqcheck:: DESTINATION ${FQCHECK_CMAKE_DIR})
    install(TARGETS fqcheck RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  endif()
  # Criteria and cases, found by name by criteria/locate.hpp.
  install(DIRECTORY criteria cases DESTINATION ${CMAKE_INSTALL_DATADIR}/fqcheck
          FILES_MATCHING PATTERN "*.toml")
  install(FILES LICENSE README.md CHANGELOG.md CITATION.cff DESTINATION ${CMAKE_INSTALL_DOCDIR})
  if(TARGET fqcheck_man)
    install(FILES ${PROJECT_BINARY_DIR}/fqcheck.1 DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
  endif()

  set(FQCHECK_INSTALL_DATA_DIR ${CMAKE_INSTALL_DATADIR}/fqcheck)
  configure_package_config_file(cmake/fqcheckConfig.cmake.in
    ${PROJECT_BINARY_DIR}/fqcheckConfig.cmake INSTALL_DESTINATION ${FQCHECK_CMAKE_DIR}
    PATH_VARS FQCHECK_INSTALL_DATA_DIR)
  write_basic_package_version_file(${PROJECT_BINARY_DIR}/fqcheckConfigVersion.cmake
    COMPATIBILITY SameMajorVersion)
  install(FILES ${PROJECT_BINARY_DIR}/fqcheckConfig.cmake
                ${PROJECT_BINARY_DIR}/fqcheckConfigVersion.cmake
          DESTINATION ${FQCHECK_CMAKE_DIR})

  # pkg-config: relative to the .pc file's own directory, so that the prefix can be moved.
  function(fqcheck_pc_path out dir)
    if(IS_ABSOLUTE "${dir}")
      set(${out} "${dir}" PARENT_SCOPE)
    else()
      set(${out} "\${prefix}/${dir}" PARENT_SCOPE)
    endif()
  endfunction()
  if(IS_ABSOLUTE "${FQCHECK_PKGCONFIG_DIR}")
    set(FQCHECK_PC_PREFIX "${CMAKE_INSTALL_PREFIX}")
  else()
    file(RELATIVE_PATH _rel ${CMAKE_INSTALL_PREFIX}/${FQCHECK_PKGCONFIG_DIR} ${CMAKE_INSTALL_PREFIX})
    string(REGEX REPLACE "/$" "" _rel "${_rel}")
    set(FQCHECK_PC_PREFIX "\${pcfiledir}/${_rel}")
  endif()
  fqcheck_pc_path(FQCHECK_PC_LIBDIR "${CMAKE_INSTALL_LIBDIR}")
  fqcheck_pc_path(FQCHECK_PC_INCLUDEDIR "${CMAKE_INSTALL_INCLUDEDIR}")
  # Static libraries: dependents before their dependencies.
  list(REVERSE _libs)
  list(TRANSFORM _libs PREPEND -l)
  list(JOIN _libs " " FQCHECK_PC_LIBS)
  configure_file(cmake/fqcheck.pc.in ${PROJECT_BINARY_DIR}/fqcheck.pc @ONLY)
  install(FILES ${PROJECT_BINARY_DIR}/fqcheck.pc DESTINATION ${FQCHECK_PKGCONFIG_DIR})
endif()

if(FQCHECK_TESTS)
  include(CTest)
  if(BUILD_TESTING)
    if(NOT FQCHECK_CLI)
      message(FATAL_ERROR "FQCHECK_TESTS needs FQCHECK_CLI: the CLI tests run the fqcheck program")
    endif()
    add_subdirectory(tests)
  endif()
endif()
if(FQCHECK_BENCH)
  add_subdirectory(bench)
endif()
if(FQCHECK_FUZZ)
  add_subdirectory(fuzz)
endif()
