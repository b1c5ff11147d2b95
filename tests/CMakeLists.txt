# GoogleTest suite, registered with CTest by label (below): `ctest -L unit`,
# `-L physics`, `-L mpi`, and `-LE slow` to leave out the long runs.
include(GoogleTest)

add_library(reefsph_testing INTERFACE)
target_link_libraries(reefsph_testing INTERFACE reefsph::core GTest::gtest GTest::gtest_main reefsph_warnings)
target_compile_definitions(reefsph_testing INTERFACE
  REEFSPH_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  REEFSPH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  REEFSPH_BINARY="$<TARGET_FILE:reefsph>")

# Every test's time limit is its release-build limit times this: the
# sanitizer build (the debug preset) runs the physics 10 to 20 times slower.
set(REEFSPH_TEST_TIMEOUT_SCALE 1 CACHE STRING "Factor on every test's time limit")
foreach(limit 60 120 300 900)
  math(EXPR timeout_${limit} "${limit} * ${REEFSPH_TEST_TIMEOUT_SCALE}")
endforeach()

# reefsph_test(NAME LABEL): one GoogleTest program, its tests registered with
# CTest under LABEL (`ctest -L` takes a regular expression):
#   unit          seconds each (`ctest -L unit`: well under a minute)
#   physics       regressions that run a scene for simulated seconds
#   physics-slow  the same, over a minute each (`-LE slow`
#                 leaves them out, `-L physics` includes them)
#   mpi           runs under mpirun and their bitwise comparison
# One label per program: gtest_discover_tests cannot pass a list of labels.
# The physics runs take one thread each (OMP_NUM_THREADS=1) and claim one
# processor, so that the test preset's two jobs run two of them at once: on
# two cores that finishes the suite sooner than one run on two threads at a
# time, since these small scenes gain only 1.2-1.4 times from a second thread
# (the flumes: 220 and 143 s on two threads one at a time, 260 and 202 s on
# one thread side by side). Results do not depend on the thread count; the
# unit and MPI tests check that.
function(reefsph_test name label)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE reefsph_testing)
  set(env "")
  if(label MATCHES "^physics")
    set(env ENVIRONMENT OMP_NUM_THREADS=1)
  endif()
  # A clean tree has no timings of earlier runs: the long runs are marked
  # costly so that CTest starts them first and packs the short ones around.
  if(label STREQUAL "physics-slow")
    list(APPEND env COST 200)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${timeout_900} LABELS ${label} PROCESSORS 1 ${env})
endfunction()

reefsph_test(test_kernels unit)
reefsph_test(test_cell_list unit)
reefsph_test(test_pair_terms unit)
reefsph_test(test_pair_loop_single unit)
reefsph_test(test_integrators unit)
reefsph_test(test_regularise unit)
reefsph_test(test_config unit)
reefsph_test(test_waves unit)
reefsph_test(test_walls unit)
reefsph_test(test_wall_images unit)
reefsph_test(test_lattice unit)
reefsph_test(test_slabs unit)
reefsph_test(test_simulation unit)
reefsph_test(test_cli unit)
reefsph_test(test_checkpoint unit)
add_dependencies(test_checkpoint reefsph)
target_link_libraries(test_checkpoint PRIVATE reefsph::parallel nlohmann_json::nlohmann_json)
reefsph_test(test_failures unit)
add_dependencies(test_failures reefsph)
target_link_libraries(test_failures PRIVATE reefsph::parallel)
add_dependencies(test_cli reefsph)
reefsph_test(test_halo_plan unit)
target_link_libraries(test_halo_plan PRIVATE reefsph::parallel)
reefsph_test(test_gauges physics)
reefsph_test(test_hydrostatic physics)
reefsph_test(test_dam_break physics)
reefsph_test(test_reef_tank physics-slow)

# The flat-bed flume, run once per scheme through the command line (CTest
# fixtures, a few minutes each); test_flat_flume reads their waves.json. The
# paper's schemes at the scene's H/dp = 8 and h = 1.5 dp; delta-plus, the
# wave scenes' scheme, at their h = 2 dp and H/dp = 5.1 (dp = 7.78 mm, 18 rows
# over the depth), where it costs a quarter as much and the paper's schemes
# lose 15% or more per wavelength.
# "second-order" is delta-plus's run with the second-order paddle
# (wave.generation); both delta-plus runs carry a gauge array every 5 cm,
# along which the second harmonic is read.
set(FLUME_RUNS "${CMAKE_CURRENT_BINARY_DIR}/flat-flume")
set(FLUME_ARRAY --set gauges.array_spacing=0.05 --set gauges.array_from=0.1 --set gauges.array_to=1.55)
set(FLUME_SETS_delta-plus --set scheme.name=delta-plus --set particles.dp=0.0077777 --set particles.h_over_dp=2.0
                          ${FLUME_ARRAY})
set(FLUME_SETS_improved --set scheme.name=improved)
set(FLUME_SETS_conventional --set scheme.name=conventional)
set(FLUME_SETS_second-order ${FLUME_SETS_delta-plus} --set wave.generation=second-order)
# Delta-plus runs its pair terms in single precision by default
# (scheme.pair_precision); "double" is its run with them in double, which
# the single one is read against.
set(FLUME_SETS_double ${FLUME_SETS_delta-plus} --set scheme.pair_precision=double)
foreach(scheme improved conventional delta-plus second-order double)
  add_test(NAME flat_flume_${scheme}
           COMMAND reefsph run "${CMAKE_CURRENT_SOURCE_DIR}/scenes/flat-flume.toml"
                   ${FLUME_SETS_${scheme}} --threads 1 --out "${FLUME_RUNS}/${scheme}" --quiet
                   --force)
  set_tests_properties(flat_flume_${scheme} PROPERTIES FIXTURES_SETUP flat_flume TIMEOUT ${timeout_900} LABELS physics-slow
                                                     PROCESSORS 1 COST 250)
endforeach()
add_executable(test_flat_flume test_flat_flume.cpp)
target_link_libraries(test_flat_flume PRIVATE reefsph_testing nlohmann_json::nlohmann_json)
target_compile_definitions(test_flat_flume PRIVATE REEFSPH_FLUME_RUNS="${FLUME_RUNS}")
gtest_discover_tests(test_flat_flume DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${timeout_60} FIXTURES_REQUIRED flat_flume
                     LABELS physics-slow)

# The standing wave's free decay with the wave scheme, six periods at
# H/dp = 8 (a CTest fixture, about two minutes on one core);
# test_standing_wave reads its gauges.
set(STANDING_WAVE_RUNS "${CMAKE_CURRENT_BINARY_DIR}/standing-wave")
add_test(NAME standing_wave_delta-plus
         COMMAND reefsph run "${PROJECT_SOURCE_DIR}/perf/scenes/standing-wave.toml" --set scheme.name=delta-plus
                 --set particles.h_over_dp=2.0 --set time.end=5.1 --threads 1 --out "${STANDING_WAVE_RUNS}/delta-plus"
                 --quiet --force)
set_tests_properties(standing_wave_delta-plus PROPERTIES FIXTURES_SETUP standing_wave TIMEOUT ${timeout_900}
                                                         LABELS physics-slow PROCESSORS 1 COST 200)
add_executable(test_standing_wave test_standing_wave.cpp)
target_link_libraries(test_standing_wave PRIVATE reefsph_testing)
target_compile_definitions(test_standing_wave PRIVATE REEFSPH_STANDING_WAVE_RUNS="${STANDING_WAVE_RUNS}")
gtest_discover_tests(test_standing_wave DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${timeout_60} FIXTURES_REQUIRED standing_wave
                     LABELS physics-slow)

# The accuracy chart's driver on its small dam-break sweep (two runs at
# a/dp = 20, about 20 s): every run gives a row with a finite error within
# the engine's Martin & Moyce bounds, the Pareto front is the non-dominated
# set, the chart is written (perf/accuracy/accuracy.py --check).
add_test(NAME accuracy_driver
         COMMAND /usr/bin/python3 "${PROJECT_SOURCE_DIR}/perf/accuracy/accuracy.py" run dam-break --sweep small
                 --fresh --check --bin $<TARGET_FILE:reefsph> --work "${CMAKE_CURRENT_BINARY_DIR}/accuracy/runs"
                 --csv "${CMAKE_CURRENT_BINARY_DIR}/accuracy/dam-break.csv")
set_tests_properties(accuracy_driver PROPERTIES TIMEOUT ${timeout_300} PROCESSORS 1 LABELS physics)

# MPI equivalence: the dam break (with the paper's improved scheme and with
# delta-plus: shifting, Antuono's diffusion and its halo refresh) and a short
# reef tank, once without mpirun
# (the one-process reference) and under mpirun at 1-4 ranks x 1-2 threads
# (CTest fixtures, a few seconds each); test_mpi_equivalence compares them.
# Ranks beyond the cores need --oversubscribe, root needs the two
# OMPI_ALLOW_RUN_AS_ROOT variables, and idle OpenMP threads must sleep
# rather than spin when ranks x threads exceeds the cores.
set(MPI_RUNS "${CMAKE_CURRENT_BINARY_DIR}/mpi")
set(MPI_ENV OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMP_WAIT_POLICY=passive)
set(MPI_SETS_dam-break
    --set particles.dp=0.0073 --set time.end=0.12 --set output.snapshot_interval=0.04
    --set output.diagnostics_interval=0.001 --set parallel.rebalance_interval=50
    --set parallel.rebalance_tolerance=1.0 --set parallel.initial=equal-width)
set(MPI_SETS_reef-tank
    --set time.end=0.06 --set settle.time=0.015 --set gauges.interval=0.003
    --set output.snapshot_interval=0.03 --set output.diagnostics_interval=0.003
    --set parallel.rebalance_interval=50)
# delta-plus with the gradient correction on the column's upper half: the
# correction pass and its halo refresh on both sides of the depth limit.
set(MPI_SETS_dam-break-delta-plus ${MPI_SETS_dam-break} --set scheme.name=delta-plus
    --set scheme.gradient_correction=surface --set scheme.gradient_correction_depth=0.15)
set(MPI_SCENE_dam-break-delta-plus dam-break)
# The conventional scheme: the leap-frog's half-step columns migrate with
# their particles (and through a checkpoint, restart_conventional below).
set(MPI_SETS_dam-break-conventional ${MPI_SETS_dam-break} --set scheme.name=conventional)
set(MPI_SCENE_dam-break-conventional dam-break)
# The reef tank runs delta-plus on the leap-frog (its shift, Antuono's
# diffusion with the step before's gradients and the wall images in one
# fused pass, the half-step columns carried across slab boundaries); the
# same on symplectic Euler: two passes, the second replaying the recorded
# pairs; this one with the second-order paddle (wave.generation).
set(MPI_SETS_reef-tank-symplectic-euler ${MPI_SETS_reef-tank} --set scheme.integrator=symplectic-euler
    --set wave.generation=second-order)
set(MPI_SCENE_reef-tank-symplectic-euler reef-tank)
# The reef tank's leap-frog pass runs in single precision by default
# (scheme.pair_precision: its cells' staged candidates, halo ones among
# them, and the float blocks); the same pass in double.
set(MPI_SETS_reef-tank-double ${MPI_SETS_reef-tank} --set scheme.pair_precision=double)
set(MPI_SCENE_reef-tank-double reef-tank)
foreach(scene dam-break reef-tank dam-break-delta-plus dam-break-conventional reef-tank-symplectic-euler
        reef-tank-double)
  set(builtin ${scene})
  if(DEFINED MPI_SCENE_${scene})
    set(builtin ${MPI_SCENE_${scene}})
  endif()
  add_test(NAME mpi_${scene}_serial
           COMMAND reefsph run ${builtin} ${MPI_SETS_${scene}} --threads 1 --out "${MPI_RUNS}/${scene}/serial" --quiet
                   --force)
  set_tests_properties(mpi_${scene}_serial PROPERTIES FIXTURES_SETUP mpi_runs TIMEOUT ${timeout_300} LABELS mpi PROCESSORS 1)
  foreach(ranks 1 2 3 4)
    foreach(threads 1 2)
      set(name mpi_${scene}_np${ranks}_t${threads})
      math(EXPR processors "${ranks} * ${threads}")
      add_test(NAME ${name}
               COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${ranks} --oversubscribe
                       $<TARGET_FILE:reefsph> run ${builtin} ${MPI_SETS_${scene}} --threads ${threads}
                       --out "${MPI_RUNS}/${scene}/np${ranks}_t${threads}" --quiet --force)
      set_tests_properties(${name} PROPERTIES FIXTURES_SETUP mpi_runs ENVIRONMENT "${MPI_ENV}" TIMEOUT ${timeout_300}
                                              PROCESSORS ${processors} LABELS mpi)
    endforeach()
  endforeach()
endforeach()
# Restarts: the short reef tank stopped part-way and resumed, each compared
# by test_mpi_equivalence with the uninterrupted one-process run above:
# stopped while settling (40 of 75 steps) on one process and resumed on two
# ranks; stopped in the run proper on two ranks (step 75 of 300) and resumed
# on three; stopped by SIGTERM and resumed on two threads; run to half its
# time.end and resumed to the full one.
set(RESTART_RUN $<TARGET_FILE:reefsph> run reef-tank ${MPI_SETS_reef-tank} --quiet)
set(RESTART_DIR "${MPI_RUNS}/reef-tank")
set(MPI_LAUNCH ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG})
add_test(NAME restart_settle
         COMMAND sh "${CMAKE_CURRENT_SOURCE_DIR}/stop_and_resume.sh" exit4 "${RESTART_DIR}/restart_settle"
                 "${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} 2 --oversubscribe $<TARGET_FILE:reefsph> resume '${RESTART_DIR}/restart_settle' --threads 1 --quiet"
                 ${RESTART_RUN} --threads 1 --stop-after-steps 40 --out "${RESTART_DIR}/restart_settle")
add_test(NAME restart_np2_np3
         COMMAND sh "${CMAKE_CURRENT_SOURCE_DIR}/stop_and_resume.sh" exit4 "${RESTART_DIR}/restart_np2_np3"
                 "${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} 3 --oversubscribe $<TARGET_FILE:reefsph> resume '${RESTART_DIR}/restart_np2_np3' --threads 1 --quiet"
                 ${MPI_LAUNCH} 2 --oversubscribe ${RESTART_RUN} --threads 1 --stop-after-steps 150
                 --out "${RESTART_DIR}/restart_np2_np3")
add_test(NAME restart_sigterm
         COMMAND sh "${CMAKE_CURRENT_SOURCE_DIR}/stop_and_resume.sh" sigterm "${RESTART_DIR}/restart_sigterm"
                 "$<TARGET_FILE:reefsph> resume '${RESTART_DIR}/restart_sigterm' --threads 2 --quiet"
                 ${RESTART_RUN} --threads 1 --out "${RESTART_DIR}/restart_sigterm")
add_test(NAME restart_extend
         COMMAND sh "${CMAKE_CURRENT_SOURCE_DIR}/stop_and_resume.sh" exit0 "${RESTART_DIR}/restart_extend"
                 "$<TARGET_FILE:reefsph> resume '${RESTART_DIR}/restart_extend' --set time.end=0.06 --threads 1 --quiet"
                 ${RESTART_RUN} --set time.end=0.03 --threads 1 --out "${RESTART_DIR}/restart_extend")
add_test(NAME restart_conventional
         COMMAND sh "${CMAKE_CURRENT_SOURCE_DIR}/stop_and_resume.sh" exit4 "${MPI_RUNS}/dam-break-conventional/restart_conventional"
                 "${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} 3 --oversubscribe $<TARGET_FILE:reefsph> resume '${MPI_RUNS}/dam-break-conventional/restart_conventional' --threads 1 --quiet"
                 ${MPI_LAUNCH} 2 --oversubscribe $<TARGET_FILE:reefsph> run dam-break ${MPI_SETS_dam-break-conventional}
                 --quiet --threads 1 --stop-after-steps 400 --out "${MPI_RUNS}/dam-break-conventional/restart_conventional")
# The reef tank's restarts above run its default, delta-plus on the
# leap-frog (half-step columns and the step before's density gradient
# through the checkpoint); the same on symplectic Euler (stopped at step 150
# of 300 on two ranks, resumed on three).
add_test(NAME restart_symplectic_euler
         COMMAND sh "${CMAKE_CURRENT_SOURCE_DIR}/stop_and_resume.sh" exit4 "${MPI_RUNS}/reef-tank-symplectic-euler/restart_symplectic_euler"
                 "${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} 3 --oversubscribe $<TARGET_FILE:reefsph> resume '${MPI_RUNS}/reef-tank-symplectic-euler/restart_symplectic_euler' --threads 1 --quiet"
                 ${MPI_LAUNCH} 2 --oversubscribe $<TARGET_FILE:reefsph> run reef-tank ${MPI_SETS_reef-tank-symplectic-euler}
                 --quiet --threads 1 --stop-after-steps 150 --out "${MPI_RUNS}/reef-tank-symplectic-euler/restart_symplectic_euler")
set_tests_properties(restart_settle restart_np2_np3 restart_conventional restart_symplectic_euler PROPERTIES FIXTURES_SETUP mpi_runs ENVIRONMENT "${MPI_ENV}"
                                                               TIMEOUT ${timeout_300} PROCESSORS 3 LABELS mpi)
set_tests_properties(restart_sigterm PROPERTIES FIXTURES_SETUP mpi_runs TIMEOUT ${timeout_300} PROCESSORS 2 LABELS mpi
                                                ENVIRONMENT OMP_WAIT_POLICY=passive)
set_tests_properties(restart_extend PROPERTIES FIXTURES_SETUP mpi_runs TIMEOUT ${timeout_300} PROCESSORS 1 LABELS mpi)
# A rank made to fail (REEFSPH_INJECT_FAULT=error:STEP:RANK) brings every
# rank down with its message within seconds (MPI_Abort), never a hang: the
# test fails on a timeout (124), a clean exit or a message without the rank.
add_test(NAME mpi_rank_failure
         COMMAND sh -c "timeout 60 \"$0\" \"$@\" > \"${MPI_RUNS}/rank_failure.log\" 2>&1; rc=$?; cat \"${MPI_RUNS}/rank_failure.log\"; [ $rc -ne 0 ] && [ $rc -ne 124 ] && grep -q 'error on rank 1: injected fault' \"${MPI_RUNS}/rank_failure.log\""
                 ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} 2 --oversubscribe $<TARGET_FILE:reefsph> run dam-break
                 --quiet --threads 1 --set time.end=0.01 --force --out "${MPI_RUNS}/rank_failure")
set_tests_properties(mpi_rank_failure PROPERTIES ENVIRONMENT "${MPI_ENV};REEFSPH_INJECT_FAULT=error:20:1" TIMEOUT ${timeout_120}
                                                 PROCESSORS 2 LABELS mpi)
# The chunked writer of the result files' rows, as one process (unit) and at
# three ranks holding different numbers of chunks (mpi). Its own main
# starts MPI.
add_executable(test_h5_rows test_h5_rows.cpp)
target_link_libraries(test_h5_rows PRIVATE reefsph::parallel GTest::gtest reefsph_warnings)
add_test(NAME h5_rows_serial COMMAND test_h5_rows)
set_tests_properties(h5_rows_serial PROPERTIES TIMEOUT ${timeout_60} LABELS unit PROCESSORS 1)
add_test(NAME h5_rows_np3 COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} 3 --oversubscribe $<TARGET_FILE:test_h5_rows>)
set_tests_properties(h5_rows_np3 PROPERTIES ENVIRONMENT "${MPI_ENV}" TIMEOUT ${timeout_60} LABELS mpi PROCESSORS 3)
add_executable(test_mpi_equivalence test_mpi_equivalence.cpp)
target_link_libraries(test_mpi_equivalence PRIVATE reefsph_testing reefsph::parallel nlohmann_json::nlohmann_json)
target_compile_definitions(test_mpi_equivalence PRIVATE REEFSPH_MPI_RUNS="${MPI_RUNS}")
gtest_discover_tests(test_mpi_equivalence DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${timeout_120} FIXTURES_REQUIRED mpi_runs
                     LABELS mpi)
