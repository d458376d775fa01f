cmake_minimum_required(VERSION 3.25)
project(wetgranular VERSION 1.0.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()
# No -ffast-math: the engine must be reproducible bit for bit and honest about NaN.
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")
add_compile_options(-Wall -Wextra -Wpedantic)
option(WETSIM_NATIVE "Tune for this machine's CPU (-march=native)" OFF)
if(WETSIM_NATIVE)
  add_compile_options(-march=native)
endif()

find_package(nlohmann_json 3 REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(Threads REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)  # numerics.threads: one large run on several cores
find_package(SQLite3 REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)

add_subdirectory(contract)
add_subdirectory(cli)
add_subdirectory(sim)
add_subdirectory(store)
add_subdirectory(sweep)

include(CTest)
if(BUILD_TESTING)
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()

# cmake --install BUILD --prefix PREFIX: the two executables in PREFIX/bin and the figure script
# in PREFIX/share/wetgranular, where an installed wetsweep looks for it.
include(GNUInstallDirs)
install(TARGETS wetsim wetsweep RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES studies/figures.py DESTINATION ${CMAKE_INSTALL_DATADIR}/wetgranular)
