# The engine. It links neither store nor sweep: the driver talks to it only through
# spec.json in and a run folder out.
# One folder per room, lowest first (docs/architecture.md): spec (the run's definition), model
# (species, laws, bridge, field), neighbours, forces, integrate, engine (one run in memory),
# io (files of a run folder); tools (benchmarks, inspection, the spec command) are a library of
# their own that only wetsim links, so that the tests' library holds no benchmark, and
# commands (wetsim's command line) belong to the executable. Includes name the room:
# "model/box.h".
set(SIM_ROOMS spec model neighbours state forces integrate engine io)
set(SIM_SOURCES)
foreach(room ${SIM_ROOMS})
  file(GLOB room_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${room}/*.cpp)
  list(APPEND SIM_SOURCES ${room_sources})
endforeach()
add_library(sim STATIC ${SIM_SOURCES})
target_include_directories(sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(sim SYSTEM PRIVATE ${HDF5_INCLUDE_DIRS})
target_link_libraries(sim PUBLIC contract nlohmann_json::nlohmann_json fmt::fmt PRIVATE ${HDF5_C_LIBRARIES}
                      OpenMP::OpenMP_CXX)

file(GLOB SIM_TOOLS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tools/*.cpp)
add_library(sim_tools STATIC ${SIM_TOOLS_SOURCES})
target_include_directories(sim_tools SYSTEM PRIVATE ${HDF5_INCLUDE_DIRS})
target_link_libraries(sim_tools PUBLIC sim PRIVATE ${HDF5_C_LIBRARIES} OpenMP::OpenMP_CXX)

# wetsim's commands (commands/: each registered with its options beside its handler), the
# executable's own: the libraries hold no command line.
file(GLOB SIM_COMMAND_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/commands/*.cpp)
add_executable(wetsim wetsim_main.cpp ${SIM_COMMAND_SOURCES})
target_include_directories(wetsim PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(wetsim PRIVATE sim_tools cli)

# The full-list kernel's AVX-512 rows: this file alone, called only where the CPU has AVX-512
# (forces/full_pair_kernel.h picks at run time). No contraction into fused multiply-adds, so its
# lanes give the scalar build's bits. (GCC 12 warns about the undefined lanes its own intrinsics
# headers start from: not this file's.)
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/forces/full_pair_rows_avx512.cpp
  PROPERTIES COMPILE_OPTIONS "-mavx512f;-mavx512bw;-mavx512vl;-mavx512dq;-ffp-contract=off;-Wno-maybe-uninitialized")
# `wetsim bench floor`'s AVX-512 loops, built as those rows are.
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/tools/arithmetic_floor_avx512.cpp
  PROPERTIES COMPILE_OPTIONS "-mavx512f;-mavx512bw;-mavx512vl;-mavx512dq;-ffp-contract=off;-Wno-maybe-uninitialized")
# Its AVX2 rows likewise, for CPUs without AVX-512 (AVX2 alone: no FMA either).
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/forces/full_pair_rows_avx2.cpp
  PROPERTIES COMPILE_OPTIONS "-mavx2;-ffp-contract=off;-Wno-maybe-uninitialized")
