include(GoogleTest)

# dome_add_test(<name> SOURCES <files...> LIBS <targets...>)
function(dome_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    DOME_BINARY="$<TARGET_FILE:dome>"
    DOME_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  dome_target_options(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 120 PROPERTIES TIMEOUT 300)
endfunction()

dome_add_test(projection_test
  SOURCES
    projection/atomic_file_test.cpp
    projection/csv_test.cpp
    projection/dome_profile_test.cpp
    projection/ideal_lens_test.cpp
    projection/sweet_spot_test.cpp
  LIBS projection)

dome_add_test(cli_test
  SOURCES
    apps/cli_test_util.cpp
    apps/project_cli_test.cpp
  LIBS projection)
add_dependencies(cli_test dome)

if(DOME_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
