# The worker contract: what wetsim and the driver agree on, defined once. Header-only, with no
# dependency of its own, so that both sides can use it and neither links the other.
add_library(contract INTERFACE)
# Included as "contract/exit_codes.h": the folder name says whose rule it is.
target_include_directories(contract INTERFACE ${PROJECT_SOURCE_DIR})
target_compile_features(contract INTERFACE cxx_std_20)
