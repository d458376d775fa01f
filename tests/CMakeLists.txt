# One GoogleTest executable per test file; ctest runs each test case on its own.
include(GoogleTest)
file(GLOB TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(src ${TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE sim sweep store Eigen3::Eigen GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    WETSIM_EXE="$<TARGET_FILE:wetsim>" WETSWEEP_EXE="$<TARGET_FILE:wetsweep>"
    TEST_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
  add_dependencies(${name} wetsim wetsweep)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endforeach()
