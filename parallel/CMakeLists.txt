# reefsph::parallel: everything that talks to MPI or (parallel) HDF5.
add_library(reefsph_parallel STATIC
  halo_plan.cpp
  mpi_domain.cpp
  mpi_session.cpp
  checkpoint.cpp
  h5_util.cpp
  snapshot_writer.cpp
)
add_library(reefsph::parallel ALIAS reefsph_parallel)
target_include_directories(reefsph_parallel PUBLIC ${PROJECT_SOURCE_DIR} ${HDF5_INCLUDE_DIRS})
# The C API only: no deprecated C++ bindings from <mpi.h>.
target_compile_definitions(reefsph_parallel PUBLIC ${HDF5_DEFINITIONS} OMPI_SKIP_MPICXX=1 MPICH_SKIP_MPICXX=1)
target_link_libraries(reefsph_parallel
  PUBLIC reefsph::core MPI::MPI_C ${HDF5_C_LIBRARIES}
  PRIVATE reefsph_warnings)
