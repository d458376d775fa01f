# The driver: studies -> runs, local workers, resume, reports. It uses the store and launches
# wetsim as separate processes; it links nothing of sim/.
file(GLOB SWEEP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM SWEEP_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/wetsweep_main.cpp)
add_library(sweep STATIC ${SWEEP_SOURCES})
target_include_directories(sweep PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sweep PUBLIC store contract nlohmann_json::nlohmann_json fmt::fmt PRIVATE Eigen3::Eigen)

add_executable(wetsweep wetsweep_main.cpp)
target_link_libraries(wetsweep PRIVATE sweep CLI11::CLI11)
# Where the figure script is found when wetsweep is run from its build folder, wherever that is.
target_compile_definitions(wetsweep PRIVATE WETGRANULAR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
