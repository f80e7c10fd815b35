cmake_minimum_required(VERSION 3.25)
project(bdem VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")
# Position-independent code everywhere: the folder libraries are static and the Python module
# (python/) is a shared object that links them.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

option(BDEM_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
add_compile_options(-Wall -Wextra)
if(BDEM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# --- dependencies: Debian packages only (scripts/setup installs them) ---------------------------
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
# The OpenMPI build of HDF5 (libhdf5-openmpi-dev, which PETSc's Debian package pulls in): a
# distributed solve writes result.h5 collectively with MPI-IO; serial runs use it as a serial
# library (no MPI starts for them).
set(HDF5_PREFER_PARALLEL ON)
# A build folder configured while bdem pinned the serial library remembers it: forget that.
if(HDF5_C_COMPILER_EXECUTABLE MATCHES "/h5cc$")
  get_cmake_property(_cached CACHE_VARIABLES)
  foreach(_v IN LISTS _cached)
    if(_v MATCHES "^HDF5_")
      unset(${_v} CACHE)
    endif()
  endforeach()
endif()
find_package(HDF5 REQUIRED COMPONENTS C)
if(NOT HDF5_IS_PARALLEL)
  message(FATAL_ERROR "FindHDF5 picked a serial HDF5 (${HDF5_C_LIBRARIES}); the distributed "
    "result writer needs the OpenMPI one: install libhdf5-openmpi-dev or point "
    "-DHDF5_C_COMPILER_EXECUTABLE at /usr/bin/h5pcc.openmpi")
endif()
find_package(OpenMP REQUIRED)
# SHA-256 of the checkpoints' contents (io/Checkpoint).
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
find_package(GTest REQUIRED)

find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)
find_library(SUITESPARSECONFIG_LIBRARY suitesparseconfig REQUIRED)
find_library(UMFPACK_LIBRARY umfpack REQUIRED)
# PETSc (Debian: petsc-dev, 3.18 with OpenMPI) through pkg-config; its headers need mpi.h.
find_package(PkgConfig REQUIRED)
# The .pc is also in the default path through Debian's alternatives; the petscdir prefixes are a
# fallback when the alternative is not set.
file(GLOB _petsc_prefixes LIST_DIRECTORIES true /usr/lib/petscdir/*/*)
list(APPEND CMAKE_PREFIX_PATH ${_petsc_prefixes})
pkg_check_modules(PETSC REQUIRED PETSc)
find_package(MPI REQUIRED COMPONENTS C)
# Only the include paths and libraries: the .pc's -D_FORTIFY_SOURCE would warn at -O0.
add_library(petsc::petsc INTERFACE IMPORTED)
target_include_directories(petsc::petsc INTERFACE ${PETSC_INCLUDE_DIRS})
target_link_libraries(petsc::petsc INTERFACE ${PETSC_LINK_LIBRARIES} MPI::MPI_C)

add_library(cholmod::cholmod INTERFACE IMPORTED)
target_include_directories(cholmod::cholmod INTERFACE ${CHOLMOD_INCLUDE_DIR})
target_link_libraries(cholmod::cholmod INTERFACE ${CHOLMOD_LIBRARY} ${SUITESPARSECONFIG_LIBRARY})
add_library(umfpack::umfpack INTERFACE IMPORTED)
target_include_directories(umfpack::umfpack INTERFACE ${CHOLMOD_INCLUDE_DIR})
target_link_libraries(umfpack::umfpack INTERFACE ${UMFPACK_LIBRARY} ${SUITESPARSECONFIG_LIBRARY})

# --- the library: one folder per concept, one static library per folder ---------------------------
# Each folder names the folders it may use (its arrows in docs/architecture.md). It is compiled
# against an include folder holding links to itself and to those folders and theirs, nothing
# else, so an include in the wrong direction ("model/" including "io/...") fails to build.
# Third-party libraries are everyone's (bdem_third_party); PETSc, OpenSSL and CHOLMOD only where
# they are used.
add_library(bdem_third_party INTERFACE)
target_include_directories(bdem_third_party SYSTEM INTERFACE ${HDF5_INCLUDE_DIRS})
target_link_libraries(bdem_third_party INTERFACE Eigen3::Eigen tomlplusplus::tomlplusplus
  nlohmann_json::nlohmann_json ${HDF5_C_LIBRARIES} MPI::MPI_C OpenMP::OpenMP_CXX)

# bdem_folder(<folder> SOURCES <files> USES <folders> [LINKS <libraries>])
function(bdem_folder folder)
  cmake_parse_arguments(A "" "" "SOURCES;USES;LINKS" ${ARGN})
  set(visible ${folder})
  foreach(dep IN LISTS A_USES)
    get_property(up GLOBAL PROPERTY BDEM_VISIBLE_${dep})
    if(NOT up)
      message(FATAL_ERROR "folder ${folder} uses ${dep}, which is not defined before it")
    endif()
    list(APPEND visible ${up})
  endforeach()
  list(REMOVE_DUPLICATES visible)
  set_property(GLOBAL PROPERTY BDEM_VISIBLE_${folder} ${visible})
  set(farm ${CMAKE_BINARY_DIR}/folder-includes/${folder})
  file(REMOVE_RECURSE ${farm})
  file(MAKE_DIRECTORY ${farm})
  foreach(v IN LISTS visible)
    file(CREATE_LINK ${PROJECT_SOURCE_DIR}/${v} ${farm}/${v} SYMBOLIC)
  endforeach()
  list(TRANSFORM A_USES PREPEND bdem_ OUTPUT_VARIABLE deps)
  if(NOT A_SOURCES) # headers only, so far
    add_library(bdem_${folder} INTERFACE)
    target_link_libraries(bdem_${folder} INTERFACE ${deps} bdem_third_party)
    return()
  endif()
  add_library(bdem_${folder} STATIC ${A_SOURCES})
  target_include_directories(bdem_${folder} PRIVATE ${farm})
  target_link_libraries(bdem_${folder} PUBLIC ${deps} bdem_third_party)
  if(A_LINKS)
    target_link_libraries(bdem_${folder} PRIVATE ${A_LINKS})
  endif()
endfunction()

bdem_folder(parallel SOURCES parallel/petsc_runtime.cpp LINKS petsc::petsc)
bdem_folder(linalg SOURCES linalg/SymmetricMatrix.cpp linalg/SparseMatrix.cpp
  linalg/lowest_eigenpair.cpp linalg/blas_threads.cpp)
bdem_folder(model USES parallel SOURCES
  model/Particles.cpp model/TrianglePacking.cpp model/RandomPacking.cpp model/PackingRelaxer.cpp
  model/Bonds.cpp model/Walls.cpp model/spatial_order.cpp
  model/Fragments.cpp model/DofLayout.cpp model/CubicPacking.cpp
  model/BondPairs.cpp)
# The force laws (interactions/Interaction.hpp): their kinematics, forces, tangents, energies.
bdem_folder(interactions USES model SOURCES
  interactions/bonded_disk.cpp interactions/wall_spring.cpp interactions/model_forces.cpp
  interactions/law_registry.cpp interactions/central.cpp interactions/bonded_disk_dynamics.cpp
  interactions/disk_contact.cpp interactions/segment_wall.cpp interactions/wall_spring_dynamics.cpp
  interactions/pair_bonds.cpp interactions/dlsm_dynamics.cpp interactions/dlsm.cpp)
bdem_folder(partition USES model parallel SOURCES partition/cut_part.cpp partition/piece_part.cpp
  partition/cut_layers.cpp)
bdem_folder(assembly USES interactions model linalg SOURCES
  assembly/DofMap.cpp assembly/assemble_stiffness.cpp assembly/BlockRows.cpp
  assembly/assemble_general.cpp
  assembly/MatrixFreeStiffness.cpp assembly/PairwiseBlockRows.cpp)
bdem_folder(solvers USES linalg parallel SOURCES
  solvers/CholmodSolver.cpp solvers/PetscSolver.cpp solvers/petsc_system.cpp
  solvers/petsc_options.cpp solvers/petsc_block_matrix.cpp solvers/petsc_assembled_matrix.cpp
  solvers/petsc_mechanism_probe.cpp solvers/particle_multigrid.cpp solvers/pc_particle_mg.cpp
  solvers/make_solver.cpp solvers/block_galerkin.cpp solvers/diagnose_mechanism.cpp solvers/nested_dissection.cpp
  solvers/UmfpackSolver.cpp
  solvers/petsc_operator.cpp
  solvers/petsc_threaded_mult.cpp
  solvers/solver_choice.cpp
  LINKS petsc::petsc cholmod::cholmod umfpack::umfpack)
bdem_folder(statics USES solvers assembly model parallel SOURCES
  statics/StaticSolve.cpp statics/solver_input.cpp statics/instability.cpp
  statics/nonsymmetric_solve.cpp statics/nonsymmetric_stability.cpp
  statics/solve_checks.cpp statics/matrix_free_solve.cpp
  statics/matrix_free_instability.cpp
  statics/SequentiallyLinear.cpp)
bdem_folder(explicit USES interactions assembly model SOURCES
  explicit/ExplicitSolver.cpp explicit/stable_time_step.cpp explicit/leapfrog_step.cpp
  explicit/checkpoint_state.cpp)
bdem_folder(reference USES solvers model linalg SOURCES
  reference/HyperElastic.cpp reference/HyperElastic3d.cpp reference/fem/Element.cpp reference/fem/Mesh.cpp
  reference/fem/Elasticity.cpp reference/fem/FemProblem.cpp reference/fem/Field.cpp)
bdem_folder(io USES explicit interactions partition model parallel SOURCES
  io/CaseKeys.cpp io/CaseKeyText.cpp io/CaseReader.cpp io/case_checks.cpp io/case_paths.cpp
  io/CaseWriter.cpp io/ResultWriter.cpp io/Summary.cpp io/History.cpp
  io/FrameWriter.cpp io/Hdf5File.cpp io/PartResultWriter.cpp io/Checkpoint.cpp io/OutputSet.cpp
  io/XdmfGrids.cpp io/GridDatasets.cpp
  io/BondPairsFile.cpp
  io/FilePacking.cpp io/FilePackingPiece.cpp
  LINKS OpenSSL::Crypto)
bdem_folder(drivers USES io statics explicit reference partition SOURCES
  drivers/build_model.cpp drivers/network.cpp drivers/static_session.cpp drivers/result_checks.cpp
  drivers/UcsTest.cpp drivers/PunchTest.cpp drivers/run_case.cpp drivers/run_explicit.cpp
  drivers/run_analyze.cpp drivers/run_sweep.cpp drivers/calibrate.cpp drivers/run_punch.cpp
  drivers/run_compare.cpp drivers/CuttingTest.cpp drivers/run_cutting.cpp drivers/StrengthTest.cpp
  drivers/run_strength.cpp drivers/ExplicitOutputs.cpp drivers/static_start.cpp
  drivers/registry.cpp
  drivers/calibrate_dlsm.cpp
  drivers/loading/LoadingTest.cpp drivers/loading/report.cpp drivers/loading/ucs.cpp
  drivers/loading/punch.cpp drivers/loading/cutting.cpp drivers/loading/strength.cpp
  drivers/packings/PackingStyle.cpp drivers/packings/triangle.cpp drivers/packings/random.cpp
  drivers/packings/file.cpp
  drivers/packings/cubic.cpp
  drivers/Ucs3dTest.cpp drivers/run_ucs3d.cpp
  drivers/run_ucs3d_explicit.cpp
  drivers/run_quasi_static.cpp
  drivers/ucs3d_parts.cpp
  drivers/solver_pick.cpp)
bdem_folder(app USES drivers SOURCES app/process.cpp)

# Everything, for the command line, the tests and the benchmarks (which may include any folder).
add_library(bdem_core INTERFACE)
target_include_directories(bdem_core INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(bdem_core INTERFACE bdem_app bdem_drivers)

add_executable(bdem app/main.cpp app/commands_solve.cpp app/commands_studies.cpp
  app/command_support.cpp app/Progress.cpp)
target_link_libraries(bdem PRIVATE bdem_core CLI11::CLI11)
target_compile_definitions(bdem PRIVATE BDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The binary lives at build/<preset>/bdem.
set_target_properties(bdem PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

enable_testing()
add_subdirectory(tests)
add_subdirectory(bench)

# Python module (python/: `import bdem`), when pybind11 and Python headers are there.
add_subdirectory(python)
