# The SQLite store. It knows nothing of the engine (sim/) or the driver (sweep/): runs reach
# it as records of text and numbers, so it links only SQLite and fmt.
# GLOBAL: the store test opens a second, raw connection and links SQLite itself.
# 3.35: schema migration 6 drops a column (ALTER TABLE ... DROP COLUMN).
find_package(SQLite3 3.35 REQUIRED GLOBAL)
find_package(fmt REQUIRED)
file(GLOB STORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(store STATIC ${STORE_SOURCES})
target_include_directories(store PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_features(store PUBLIC cxx_std_20)
target_link_libraries(store PRIVATE SQLite::SQLite3 fmt::fmt)
