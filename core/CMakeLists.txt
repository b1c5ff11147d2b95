# reefsph::core: physics, storage, neighbour search, scenes. No MPI here:
# this target does not link MPI (parallel/ does).
add_library(reefsph_core STATIC
  geometry/lattice.cpp
  geometry/walls.cpp
  physics/scheme.cpp
  run/simulation.cpp
  scene/builtin_scenes.cpp
  scene/config.cpp
  scene/keys.cpp
  scene/scene.cpp
  waves/gauges.cpp
  waves/waves.cpp
)
add_library(reefsph::core ALIAS reefsph_core)
target_include_directories(reefsph_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(reefsph_core
  PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX PkgConfig::TOMLPP
  PRIVATE reefsph_warnings)
