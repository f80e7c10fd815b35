include(GoogleTest)
# Parameterised tests (TEST_P) name their instances (Prefix/Suite.Test/r0p2): NO_PRETTY_VALUES
# keeps the ctest names to those, without the "# GetParam() = ..." gtest lists beside them (an
# executable that gains a TEST_P takes it too).

add_executable(bdem_tests
  test_packing_bonds.cpp test_bond_law.cpp test_assembly.cpp test_mechanism.cpp test_ucs.cpp
  test_case_file.cpp test_result_writer.cpp test_frame_writer.cpp test_explicit.cpp
  test_crosscheck.cpp test_hyper_elastic.cpp test_file_packing.cpp test_random_packing.cpp
  test_sweep.cpp test_calibrate.cpp test_random_poisson.cpp test_fem.cpp
  test_compare.cpp test_block_rows.cpp test_partition.cpp test_breakage.cpp
  test_segment_walls.cpp test_checkpoint.cpp test_cutting.cpp test_strength.cpp test_static_start.cpp
  test_output_set.cpp test_registry.cpp test_interactions.cpp test_rigid_modes.cpp
  test_central.cpp test_thread_partials.cpp test_affine_3d.cpp test_umfpack.cpp
  test_cubic_packing.cpp test_dlsm.cpp test_dlsm_static.cpp test_dlsm_stability.cpp
  test_instability.cpp
  test_dlsm_explicit.cpp
  test_dlsm_pair.cpp
  test_dlsm_pair_stability.cpp
  test_dlsm_time_step.cpp
  test_dlsm_parts.cpp
  test_quasi_static.cpp
  test_bond_pairs.cpp
  test_solver_choice.cpp)
target_link_libraries(bdem_tests PRIVATE bdem_core GTest::gtest GTest::gtest_main)
target_compile_definitions(bdem_tests PRIVATE BDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(bdem_tests DISCOVERY_TIMEOUT 60 NO_PRETTY_VALUES PROPERTIES TIMEOUT 600)

# PETSc starts OpenMPI, whose plugins keep allocations past MPI_Finalize (and are unloaded, so
# LeakSanitizer cannot even name them): leak checking is off for this executable only; the
# address and undefined-behaviour checks stay on.
add_executable(bdem_petsc_tests test_petsc.cpp test_particle_multigrid.cpp
  test_dlsm_matrix_free.cpp
  test_matrix_free_instability.cpp
  test_block_galerkin.cpp
  test_solver_auto.cpp)
target_link_libraries(bdem_petsc_tests PRIVATE bdem_core petsc::petsc GTest::gtest GTest::gtest_main)
target_compile_definitions(bdem_petsc_tests PRIVATE BDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# (A parameterised suite's tests are named Prefix/Suite.Test/Param: PetscFaults/* is theirs.)
gtest_discover_tests(bdem_petsc_tests DISCOVERY_TIMEOUT 60 NO_PRETTY_VALUES
  TEST_FILTER "-PetscFaults.*:PetscFaults/*"
  PROPERTIES TIMEOUT 600 ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0:abort_on_error=0")
# Mechanisms, non-converging and misspelt options on the PETSc path (label faults).
gtest_discover_tests(bdem_petsc_tests DISCOVERY_TIMEOUT 60 NO_PRETTY_VALUES
  TEST_FILTER "PetscFaults.*:PetscFaults/*"
  PROPERTIES TIMEOUT 600 LABELS faults ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0:abort_on_error=0")

# The command line as a user meets it: exit status and messages of the real binary.
add_executable(bdem_cli_tests test_cli.cpp test_cli_commands.cpp)
target_link_libraries(bdem_cli_tests PRIVATE GTest::gtest GTest::gtest_main)
target_include_directories(bdem_cli_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(bdem_cli_tests PRIVATE BDEM_EXE="$<TARGET_FILE:bdem>"
  BDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(bdem_cli_tests bdem)
gtest_discover_tests(bdem_cli_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

# The table of case keys against the reader, the writer, `bdem static --help` and
# docs/case-files.md.
add_executable(bdem_case_keys_tests test_case_keys.cpp)
target_link_libraries(bdem_case_keys_tests PRIVATE bdem_core GTest::gtest GTest::gtest_main)
target_compile_definitions(bdem_case_keys_tests PRIVATE BDEM_EXE="$<TARGET_FILE:bdem>"
  BDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(bdem_case_keys_tests bdem)
gtest_discover_tests(bdem_case_keys_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

# Damaged, edited and inconsistent checkpoints, in the library and through `bdem resume`.
add_executable(bdem_checkpoint_faults test_checkpoint_faults.cpp)
target_link_libraries(bdem_checkpoint_faults PRIVATE bdem_core OpenSSL::Crypto GTest::gtest
  GTest::gtest_main)
target_compile_definitions(bdem_checkpoint_faults PRIVATE BDEM_EXE="$<TARGET_FILE:bdem>")
add_dependencies(bdem_checkpoint_faults bdem)
gtest_discover_tests(bdem_checkpoint_faults DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600
  LABELS faults)

# Fault injection on the real binary (label `faults`): a disk that fails on cue (fault_shim.c,
# preloaded; built without the sanitizers, whose runtime the preloaded library must not pull in)
# and signals at random points.
add_library(bdem_fault_shim SHARED fault_shim.c)
target_compile_options(bdem_fault_shim PRIVATE -fno-sanitize=all)
target_link_options(bdem_fault_shim PRIVATE -fno-sanitize=all)
target_link_libraries(bdem_fault_shim PRIVATE ${CMAKE_DL_LIBS})
add_executable(bdem_fault_tests test_faults.cpp)
# bdem_core for the roll-back a killed commit leaves to the next run (io/OutputSet).
target_link_libraries(bdem_fault_tests PRIVATE bdem_core GTest::gtest GTest::gtest_main)
target_compile_definitions(bdem_fault_tests PRIVATE BDEM_EXE="$<TARGET_FILE:bdem>"
  BDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}" FAULT_SHIM="$<TARGET_FILE:bdem_fault_shim>"
  $<$<BOOL:${BDEM_SANITIZE}>:BDEM_SANITIZED>)
add_dependencies(bdem_fault_tests bdem bdem_fault_shim)
gtest_discover_tests(bdem_fault_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 LABELS faults)

# `bdem static` under mpiexec -n 2 (solver.type = petsc) gives the 1-rank answer.
find_program(BDEM_MPIEXEC NAMES mpiexec mpirun HINTS "${MPIEXEC_EXECUTABLE}")
if(BDEM_MPIEXEC)
  add_test(NAME mpi_same_answer
    COMMAND sh "${CMAKE_CURRENT_SOURCE_DIR}/mpi_same_answer.sh" "$<TARGET_FILE:bdem>"
            "${BDEM_MPIEXEC}" "${PROJECT_SOURCE_DIR}" "${CMAKE_CURRENT_BINARY_DIR}/mpi_same_answer")
  # Under mpirun one rank prints and writes; one-process commands are refused.
  add_test(NAME mpi_studies
    COMMAND sh "${CMAKE_CURRENT_SOURCE_DIR}/mpi_studies.sh" "$<TARGET_FILE:bdem>"
            "${BDEM_MPIEXEC}" "${PROJECT_SOURCE_DIR}" "${CMAKE_CURRENT_BINARY_DIR}/mpi_studies")
  # Mechanisms, short solves, misspelt options and one-rank errors on 2 ranks (label faults).
  add_test(NAME mpi_faults
    COMMAND sh "${CMAKE_CURRENT_SOURCE_DIR}/mpi_faults.sh" "$<TARGET_FILE:bdem>"
            "${BDEM_MPIEXEC}" "${PROJECT_SOURCE_DIR}" "${CMAKE_CURRENT_BINARY_DIR}/mpi_faults")
  set_tests_properties(mpi_faults PROPERTIES LABELS faults)
  # The 3D DLSM UCS on 2 and 3 ranks (both operators) gives the 1-rank answer.
  add_test(NAME mpi_3d_same_answer
    COMMAND sh "${CMAKE_CURRENT_SOURCE_DIR}/mpi_3d_same_answer.sh" "$<TARGET_FILE:bdem>"
            "${BDEM_MPIEXEC}" "${PROJECT_SOURCE_DIR}" "${CMAKE_CURRENT_BINARY_DIR}/mpi_3d_same_answer")
  set_tests_properties(mpi_same_answer mpi_studies mpi_faults mpi_3d_same_answer
    PROPERTIES TIMEOUT 300 ENVIRONMENT
    "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;ASAN_OPTIONS=detect_leaks=0")
endif()

# Faults: inputs and states that once ended in exit 0 with a wrong answer or lost results
# (ctest -L faults runs them alone).
add_executable(bdem_result_check_tests test_result_checks.cpp)
target_link_libraries(bdem_result_check_tests PRIVATE bdem_core GTest::gtest GTest::gtest_main)
gtest_discover_tests(bdem_result_check_tests DISCOVERY_TIMEOUT 60 NO_PRETTY_VALUES
  PROPERTIES TIMEOUT 600 LABELS faults)

# Fault tests (label faults): every numeric case key at extreme values and the ends of its range,
# case paths that are not files, models beyond memory; the real binary on small models.
add_executable(bdem_extreme_keys_tests test_extreme_keys.cpp)
target_link_libraries(bdem_extreme_keys_tests PRIVATE bdem_core GTest::gtest GTest::gtest_main)
target_compile_definitions(bdem_extreme_keys_tests PRIVATE BDEM_EXE="$<TARGET_FILE:bdem>"
  BDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(bdem_extreme_keys_tests bdem)
gtest_discover_tests(bdem_extreme_keys_tests DISCOVERY_TIMEOUT 60
  PROPERTIES TIMEOUT 600 LABELS faults)

# The 3D model (cubic packing, DLSM) through case files and the command line, against the
# library's own solve and the affine theory.
add_executable(bdem_cli3d_tests test_cli_3d.cpp
  test_cli_3d_explicit.cpp)
target_link_libraries(bdem_cli3d_tests PRIVATE bdem_core GTest::gtest GTest::gtest_main)
target_compile_definitions(bdem_cli3d_tests PRIVATE BDEM_EXE="$<TARGET_FILE:bdem>"
  BDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(bdem_cli3d_tests bdem)
# Some of its runs take the PETSc path, whose Open MPI start-up leaves allocations LeakSanitizer
# reports at exit (as for bdem_petsc_tests): leaks are not checked in these runs.
gtest_discover_tests(bdem_cli3d_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600
  ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0:abort_on_error=0")

# The 3D DLSM's studies through the command line: calibrate (closed form and check solve), the
# plane-strain punch and its comparison with the plane-strain FEM.
add_executable(bdem_cli3d_studies_tests test_cli_3d_studies.cpp)
target_link_libraries(bdem_cli3d_studies_tests PRIVATE bdem_core GTest::gtest GTest::gtest_main)
target_compile_definitions(bdem_cli3d_studies_tests PRIVATE BDEM_EXE="$<TARGET_FILE:bdem>"
  BDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(bdem_cli3d_studies_tests bdem)
gtest_discover_tests(bdem_cli3d_studies_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600
  ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0:abort_on_error=0")

# result.xdmf read by meshio (not bdem's reader) against result.h5 and the runs' physics, and
# after its folder is moved (docs/output.md). Skipped, saying so, without python3-meshio.
add_test(NAME xdmf_readback
  COMMAND /usr/bin/python3 "${CMAKE_CURRENT_SOURCE_DIR}/xdmf_readback.py" "$<TARGET_FILE:bdem>"
          "${PROJECT_SOURCE_DIR}" "${CMAKE_CURRENT_BINARY_DIR}/xdmf_readback")
set_tests_properties(xdmf_readback PROPERTIES TIMEOUT 600 SKIP_RETURN_CODE 77)

# scripts/paraview_view.py under ParaView's own Python (pvpython or pvbatch): a static and an
# explicit run give a picture. Skipped, saying so, where ParaView is not installed.
add_test(NAME paraview_view
  COMMAND sh "${CMAKE_CURRENT_SOURCE_DIR}/paraview_view.sh" "$<TARGET_FILE:bdem>"
          "${PROJECT_SOURCE_DIR}" "${CMAKE_CURRENT_BINARY_DIR}/paraview_view")
set_tests_properties(paraview_view PROPERTIES TIMEOUT 600 SKIP_RETURN_CODE 77)
