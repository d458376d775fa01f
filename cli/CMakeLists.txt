# What both tools' command lines share (header-only): their --version and how a usage error is
# told (exit 2, the offending word and the nearest valid one). Links CLI11 and the contract
# (the exit codes, the nearest word).
# The flags that shape the code: the build type's, any the user added, and -march=native.
string(TOUPPER "${CMAKE_BUILD_TYPE}" build_type_upper)
string(STRIP "${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${build_type_upper}}" code_flags)
if(WETSIM_NATIVE)
  string(APPEND code_flags " -march=native")
endif()
add_custom_target(version_header
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${CMAKE_BINARY_DIR}/generated/version.h
          -DVERSION=${PROJECT_VERSION} -DBUILD_TYPE=${CMAKE_BUILD_TYPE}
          "-DCOMPILER=${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}"
          "-DFLAGS=${code_flags}"
          -P ${PROJECT_SOURCE_DIR}/cmake/write_version.cmake
  VERBATIM
  BYPRODUCTS ${CMAKE_BINARY_DIR}/generated/version.h
  COMMENT "version.h: the git commit of this build")
add_library(cli INTERFACE)
add_dependencies(cli version_header)
target_include_directories(cli INTERFACE ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(cli INTERFACE contract CLI11::CLI11)
