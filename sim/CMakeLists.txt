# The engine. It links neither store nor sweep: the driver talks to it only through
# spec.json in and a run folder out.
file(GLOB SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM SIM_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/wetsim_main.cpp)
add_library(sim STATIC ${SIM_SOURCES})
target_include_directories(sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(sim SYSTEM PRIVATE ${HDF5_INCLUDE_DIRS})
target_link_libraries(sim PUBLIC nlohmann_json::nlohmann_json fmt::fmt PRIVATE ${HDF5_C_LIBRARIES}
                      OpenMP::OpenMP_CXX)

add_executable(wetsim wetsim_main.cpp)
target_link_libraries(wetsim PRIVATE sim CLI11::CLI11)
