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
# HDF5 before MPI: the static archive calls MPI, and with --as-needed a
# shared library is kept only for the references that precede it.
target_link_libraries(reefsph_parallel
  PUBLIC reefsph::core ${HDF5_C_LIBRARIES} MPI::MPI_C
  PRIVATE reefsph_warnings)
