find_package(Catch2 2.13 REQUIRED CONFIG)
include(Catch)

# Catch2's main is compiled once and shared by every area's test program.
add_library(fqcheck_catch_main OBJECT catch_main.cpp)
target_link_libraries(fqcheck_catch_main PUBLIC Catch2::Catch2)

set(FQCHECK_TEST_DATA_DIR ${CMAKE_CURRENT_SOURCE_DIR}/data)

# tests/<area>/*.cpp -> fqcheck_<area>_tests, one test file per header.
function(fqcheck_area_tests area)
  file(GLOB _t CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/*.cpp)
  if(NOT _t)
    return()
  endif()
  add_executable(fqcheck_${area}_tests ${_t} $<TARGET_OBJECTS:fqcheck_catch_main>)
  # An area's tests link only that area (and what it depends on), so that work in progress
  # elsewhere does not break them; cross-area suites (golden, cli) link everything.
  if(TARGET fqcheck_${area})
    set(_lib fqcheck::${area})
  elseif(area STREQUAL "golden")
    set(_lib fqcheck::evaluation)
  else()
    set(_lib fqcheck::fqcheck)
  endif()
  target_link_libraries(fqcheck_${area}_tests PRIVATE ${_lib} Catch2::Catch2 fqcheck_warnings)
  target_include_directories(fqcheck_${area}_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(fqcheck_${area}_tests PRIVATE
    FQCHECK_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    FQCHECK_TEST_DATA_DIR="${FQCHECK_TEST_DATA_DIR}"
    FQCHECK_BINARY="$<TARGET_FILE:fqcheck>")
  if(area STREQUAL "cli")
    add_dependencies(fqcheck_${area}_tests fqcheck)
  endif()
  catch_discover_tests(fqcheck_${area}_tests TEST_PREFIX "${area}: "
                       WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
endfunction()

foreach(area core model control sim modal measure criteria io flighttest evaluation report cli golden)
  fqcheck_area_tests(${area})
endforeach()
