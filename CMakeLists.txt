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
# The Python package `wetgranular` (python/wetgranular: the store as pandas DataFrames, through
# wetsweep) goes where Debian's python3 finds packages of that prefix (PREFIX/lib/python3.X/
# dist-packages: /usr/local/lib/python3.11/dist-packages for the default prefix), with the
# path of the installed wetsweep written beside it. From the source tree it needs no install:
# PYTHONPATH=python finds build/sweep/wetsweep by itself.
if(EXISTS /usr/bin/python3 AND NOT Python3_EXECUTABLE)
  set(Python3_EXECUTABLE /usr/bin/python3)  # Debian's, not one a version manager put first
endif()
find_package(Python3 COMPONENTS Interpreter REQUIRED)
set(WETGRANULAR_PYTHON_DIR
    "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages"
    CACHE STRING "where cmake --install puts the wetgranular package (relative: under PREFIX)")
install(DIRECTORY python/wetgranular DESTINATION ${WETGRANULAR_PYTHON_DIR}
        PATTERN __pycache__ EXCLUDE)
install(CODE "
  set(dir \"${WETGRANULAR_PYTHON_DIR}\")
  if(NOT IS_ABSOLUTE \"\${dir}\")
    set(dir \"\${CMAKE_INSTALL_PREFIX}/\${dir}\")
  endif()
  file(WRITE \"\$ENV{DESTDIR}\${dir}/wetgranular/_installed.py\"
       \"# Written by cmake --install: the wetsweep installed with this package.\\nWETSWEEP = '\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_BINDIR}/wetsweep'\\n\")
")
