# Unit tests (GoogleTest, run by ctest). Python tests live in tests/python (pytest).
find_package(GTest REQUIRED)
include(GoogleTest)

# sph_unit_test(<name> [libraries...]): builds tests/unit/<name>.C against gtest_main
function(sph_unit_test name)
    add_executable(${name} ${CMAKE_CURRENT_SOURCE_DIR}/unit/${name}.C)
    target_link_libraries(${name} PRIVATE GTest::gtest_main ${ARGN})
    gtest_discover_tests(${name} WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/unit
                         DISCOVERY_TIMEOUT 60)
endfunction()

include(${CMAKE_CURRENT_SOURCE_DIR}/unit/CMakeLists.txt)

# Benchmarks (not tests: they print figures)
add_executable(benchDroplets ${CMAKE_CURRENT_SOURCE_DIR}/bench/benchDroplets.C)
target_link_libraries(benchDroplets PRIVATE sphModels)
