# One GoogleTest executable per test file; ctest runs each test case on its own. Each links
# only the library it tests (and what that library brings): the engine's tests link sim, the
# store's store, the driver's sweep (which brings store); the command-line tests link none and
# talk to the executables as a user does.
include(GoogleTest)

set(SIM_TESTS test_arrest_and_drift test_checkpoint test_cosine_field test_dynamics
    test_h5_run_file test_hard_cases test_ladder_verdict test_neighbour_list test_pair_forces
    test_physics_smoke test_protocols test_spec_errors test_spec_fuzz test_spec_json test_wetsim_cli
    test_bridge_events test_full_pair_kernel test_arithmetic_floor test_run_documents
    test_trajectory_bits test_bridge_law)
set(STORE_TESTS test_store test_store_schema)
set(SWEEP_TESTS test_adaptive_studies test_collapse test_executor test_session test_slurm_queue
    test_study test_study_fuzz test_threshold_estimate test_noisy_likelihood test_fs_coverage
    test_status_pages test_fluidization)
set(CLI_TESTS test_faults test_wetsweep_cli test_reference_pages test_usage_errors
    test_study_admin test_physics_output test_html_report test_notify test_export
    test_python_package test_house_rules)
set(SLURM_TESTS test_slurm_cluster test_slurm_driver test_slurm_pack)
set(SLURM_LIMIT_TESTS test_slurm_limits)

function(wet_test name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${ARGN} GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    WETSIM_EXE="$<TARGET_FILE:wetsim>" WETSWEEP_EXE="$<TARGET_FILE:wetsweep>"
    TEST_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}" WETGRANULAR_BUILD_DIR="${CMAKE_BINARY_DIR}")
  add_dependencies(${name} wetsim wetsweep)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

# The tests' own bridge law is built into the full kernel's SIMD rows in files compiled as the
# engine's rows are (sim/CMakeLists.txt).
set(BRIDGE_LAW_ROWS ${CMAKE_CURRENT_SOURCE_DIR}/bridge_law_rows_avx2.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/bridge_law_rows_avx512.cpp)
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/bridge_law_rows_avx512.cpp
  PROPERTIES COMPILE_OPTIONS "-mavx512f;-mavx512bw;-mavx512vl;-mavx512dq;-ffp-contract=off;-Wno-maybe-uninitialized")
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/bridge_law_rows_avx2.cpp
  PROPERTIES COMPILE_OPTIONS "-mavx2;-ffp-contract=off;-Wno-maybe-uninitialized")

# The benchmarks' own tests (their arithmetic, the ladders' verdicts) link the tools library;
# every other engine test links the engine alone.
set(SIM_TOOLS_TESTS test_arithmetic_floor test_ladder_verdict)
foreach(t ${SIM_TESTS})
  if(t IN_LIST SIM_TOOLS_TESTS)
    wet_test(${t} sim_tools)
  else()
    wet_test(${t} sim)
  endif()
endforeach()
# It builds the half loop (a template) itself, with its OpenMP parts.
target_sources(test_bridge_law PRIVATE ${BRIDGE_LAW_ROWS})
target_link_libraries(test_bridge_law PRIVATE OpenMP::OpenMP_CXX)
# The store test opens a second, raw connection to check what the store wrote.
foreach(t ${STORE_TESTS})
  wet_test(${t} store SQLite::SQLite3)
endforeach()
foreach(t ${SWEEP_TESTS})
  wet_test(${t} sweep)
endforeach()
# The archive test writes lying archives with libarchive itself, reads them back with the
# driver's reader, and builds an older store schema with a raw SQLite connection.
set(ARCHIVE_TESTS test_archive)
find_package(LibArchive REQUIRED)
wet_test(test_archive sweep LibArchive::LibArchive SQLite::SQLite3)
foreach(t ${CLI_TESTS})
  wet_test(${t} nlohmann_json::nlohmann_json fmt::fmt)
endforeach()

# The Slurm tests run on a one-node cluster on localhost that the fixture `slurm` starts before
# them and stops after them (scripts/slurm_cluster.sh; its own slurm.conf in the build folder,
# never /etc/slurm). If the cluster cannot start, the start fails with the daemons' logs and
# every Slurm test fails with it: none is skipped.
set(SLURM_DIR ${CMAKE_BINARY_DIR}/slurm)
add_test(NAME slurm_cluster_start
         COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/slurm_cluster.sh start ${SLURM_DIR})
add_test(NAME slurm_cluster_stop
         COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/slurm_cluster.sh stop ${SLURM_DIR})
set_tests_properties(slurm_cluster_start PROPERTIES FIXTURES_SETUP slurm TIMEOUT 180)
set_tests_properties(slurm_cluster_stop PROPERTIES FIXTURES_CLEANUP slurm TIMEOUT 60)
# A test of a one-node cluster: the cluster's folder (where its slurm.conf is) and its fixture.
function(slurm_test name dir fixture)
  add_executable(${name} ${name}.cpp)
  # The driver's Slurm pieces are in sweep (test_slurm_cluster uses none of them).
  target_link_libraries(${name} PRIVATE sweep GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE SLURM_DIR="${dir}"
    SLURM_SCRIPT="${PROJECT_SOURCE_DIR}/scripts/slurm_cluster.sh"
    TEST_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
    WETSIM_EXE="$<TARGET_FILE:wetsim>" WETSWEEP_EXE="$<TARGET_FILE:wetsweep>")
  add_dependencies(${name} wetsim wetsweep)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600
                       FIXTURES_REQUIRED ${fixture} ENVIRONMENT "SLURM_CONF=${dir}/slurm.conf")
endfunction()
foreach(t ${SLURM_TESTS})
  slurm_test(${t} ${SLURM_DIR} slurm)
endforeach()

# The queue's limits are tried on a second one-node cluster beside the first (its own ports and
# folder), whose slurm.conf sets them low: MaxArraySize 3, MaxJobCount 6, finished jobs kept
# 5 s (MinJobAge); its controller is stopped and started again by the test itself.
set(SLURM_LIMITED_DIR ${CMAKE_BINARY_DIR}/slurm_limited)
set(SLURM_LIMITS "MaxArraySize=3\nMaxJobCount=6\nMinJobAge=5")
add_test(NAME slurm_limited_start
         COMMAND env SLURM_CLUSTER_PORT=6827 "SLURM_CLUSTER_EXTRA=${SLURM_LIMITS}"
                 bash ${PROJECT_SOURCE_DIR}/scripts/slurm_cluster.sh start ${SLURM_LIMITED_DIR})
add_test(NAME slurm_limited_stop
         COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/slurm_cluster.sh stop ${SLURM_LIMITED_DIR})
set_tests_properties(slurm_limited_start PROPERTIES FIXTURES_SETUP slurm_limited TIMEOUT 180)
set_tests_properties(slurm_limited_stop PROPERTIES FIXTURES_CLEANUP slurm_limited TIMEOUT 60)
foreach(t ${SLURM_LIMIT_TESTS})
  slurm_test(${t} ${SLURM_LIMITED_DIR} slurm_limited)
endforeach()

# The fake worker of the driver-level F_s tests (fake_wetsim.cpp): synthetic verdicts, the spec
# oracle handed to the real wetsim.
add_executable(fake_wetsim fake_wetsim.cpp)
target_include_directories(fake_wetsim PRIVATE ${PROJECT_SOURCE_DIR}/sweep)
target_link_libraries(fake_wetsim PRIVATE contract nlohmann_json::nlohmann_json fmt::fmt)
target_compile_definitions(fake_wetsim PRIVATE WETSIM_EXE="$<TARGET_FILE:wetsim>")
add_dependencies(test_fs_coverage fake_wetsim)
# Trials to a 2 % interval, design against bisection (studies/fs_estimate/coverage.sh).
add_executable(fs_design_compare fs_design_compare.cpp)
target_include_directories(fs_design_compare PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fs_design_compare PRIVATE sweep)
target_compile_definitions(test_fs_coverage PRIVATE FAKE_WETSIM_EXE="$<TARGET_FILE:fake_wetsim>")

# Every test file is in one of the lists above (a new one that is not would silently not run).
file(GLOB TEST_SOURCES RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(src ${TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  if(NOT name IN_LIST SIM_TESTS AND NOT name IN_LIST STORE_TESTS AND NOT name IN_LIST SWEEP_TESTS
     AND NOT name IN_LIST CLI_TESTS AND NOT name IN_LIST SLURM_TESTS
     AND NOT name IN_LIST SLURM_LIMIT_TESTS AND NOT name IN_LIST ARCHIVE_TESTS)
    message(FATAL_ERROR "tests/${src} is in no list of tests/CMakeLists.txt")
  endif()
endforeach()

# The fault campaign's short form (studies/reliability/fault_campaign.py): at least 20 random kill -9 of the
# driver, single workers and everything, over four small studies (fixed, ramp, bisection,
# branches), then every run bit for bit against a straight reference and the store checked.
# The seed is drawn from the clock and printed first: replay a failure with --seed.
add_test(NAME FaultCampaign.TwentyKillsLoseNothingLocally
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/studies/reliability/fault_campaign.py kill
                 --build ${CMAKE_BINARY_DIR} --work ${CMAKE_BINARY_DIR}/fault_campaign/local
                 --kills 20 --fresh)
set_tests_properties(FaultCampaign.TwentyKillsLoseNothingLocally PROPERTIES TIMEOUT 600)
add_test(NAME FaultCampaign.KillsLoseNothingOnSlurm
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/studies/reliability/fault_campaign.py kill
                 --build ${CMAKE_BINARY_DIR} --work ${CMAKE_BINARY_DIR}/fault_campaign/slurm
                 --kills 10 --backend slurm --fresh)
set_tests_properties(FaultCampaign.KillsLoseNothingOnSlurm PROPERTIES TIMEOUT 600
                     FIXTURES_REQUIRED slurm ENVIRONMENT "SLURM_CONF=${SLURM_DIR}/slurm.conf")
