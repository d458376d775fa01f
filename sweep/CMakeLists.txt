# The driver: studies -> runs, local workers, resume, reports. It uses the store and launches
# wetsim as separate processes; it links nothing of sim/.
# One folder per room, lowest first (docs/architecture.md, "The parts"): study (definitions,
# expansion, wetsim's verdict on the specs, registration), common (what the driver, the reports
# and the archive share: the child-process runner, the store access, run labels, the whole-file
# writer, a result's row and stamp), estimate (F_s from trials: the threshold model, its
# intervals, survival curves), plans (adaptive plans), driver (launch, resume, the session,
# ingest) with its backends beside it in driver/local, driver/slurm and driver/pack, report
# (results, collapse, figures, the commands that read a store), archive (moving a study: archive
# and restore, above report, whose verification it uses), commands (the command line: each
# command with its options beside what it does, and the table of them that main runs).
# Includes name the room: "study/study.h", "driver/slurm/slurm_queue.h".
set(SWEEP_ROOMS study common estimate plans driver driver/local driver/slurm driver/pack report
    archive commands)
set(SWEEP_SOURCES)
foreach(room ${SWEEP_ROOMS})
  file(GLOB room_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${room}/*.cpp)
  list(APPEND SWEEP_SOURCES ${room_sources})
endforeach()
add_library(sweep STATIC ${SWEEP_SOURCES})
target_include_directories(sweep PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# libarchive writes and reads the archives' zstd-compressed tar, libcrypto their SHA-256.
find_package(LibArchive 3.3 REQUIRED)
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
target_link_libraries(sweep PUBLIC store contract cli nlohmann_json::nlohmann_json fmt::fmt
                      PRIVATE Eigen3::Eigen LibArchive::LibArchive OpenSSL::Crypto)

add_executable(wetsweep wetsweep_main.cpp)
target_link_libraries(wetsweep PRIVATE sweep cli)
# Where the figure script is found when wetsweep is run from its build folder, wherever that is.
target_compile_definitions(wetsweep PRIVATE WETGRANULAR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
