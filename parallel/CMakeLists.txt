# reefsph::parallel: everything that talks to MPI or (parallel) HDF5.
add_library(reefsph_parallel STATIC
  snapshot_writer.cpp
)
add_library(reefsph::parallel ALIAS reefsph_parallel)
target_include_directories(reefsph_parallel PUBLIC ${PROJECT_SOURCE_DIR} ${HDF5_INCLUDE_DIRS})
target_compile_definitions(reefsph_parallel PUBLIC ${HDF5_DEFINITIONS})
target_link_libraries(reefsph_parallel
  PUBLIC reefsph::core MPI::MPI_C ${HDF5_C_LIBRARIES}
  PRIVATE reefsph_warnings)
