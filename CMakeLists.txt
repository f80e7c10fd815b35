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

# --- the library: one folder per concept -----------------------------------------------------------
add_library(bdem_core STATIC
  model/Particles.cpp model/TrianglePacking.cpp model/RandomPacking.cpp model/PackingRelaxer.cpp model/FilePacking.cpp model/FilePackingPiece.cpp model/Bonds.cpp model/BondLaw.cpp model/Walls.cpp
  model/Model.cpp model/spatial_order.cpp model/Partition.cpp model/PiecePart.cpp model/Fragments.cpp
  assembly/DofMap.cpp assembly/SymmetricMatrix.cpp assembly/assemble_stiffness.cpp assembly/BlockRows.cpp
  solvers/CholmodSolver.cpp solvers/PetscSolver.cpp solvers/petsc_runtime.cpp solvers/particle_multigrid.cpp solvers/make_solver.cpp solvers/diagnose_mechanism.cpp solvers/nested_dissection.cpp
  solvers/StaticSolve.cpp
  io/CaseFile.cpp io/CaseWriter.cpp io/ResultWriter.cpp io/Summary.cpp io/History.cpp io/FrameWriter.cpp io/Hdf5File.cpp io/PartResultWriter.cpp io/Checkpoint.cpp io/OutputSet.cpp
  cases/build_model.cpp cases/result_checks.cpp cases/UcsTest.cpp cases/PunchTest.cpp cases/run_case.cpp cases/run_explicit.cpp cases/run_analyze.cpp cases/run_sweep.cpp cases/calibrate.cpp cases/run_punch.cpp cases/run_compare.cpp cases/CuttingTest.cpp cases/run_cutting.cpp cases/StrengthTest.cpp cases/run_strength.cpp cases/ExplicitOutputs.cpp cases/static_start.cpp
  app/process.cpp
  explicit/ExplicitSolver.cpp explicit/Contacts.cpp explicit/SegmentContacts.cpp
  reference/HyperElastic.cpp
  reference/fem/Element.cpp reference/fem/Mesh.cpp reference/fem/Elasticity.cpp reference/fem/FemProblem.cpp reference/fem/Field.cpp
)
target_include_directories(bdem_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(bdem_core SYSTEM PUBLIC ${HDF5_INCLUDE_DIRS})
target_link_libraries(bdem_core PUBLIC Eigen3::Eigen tomlplusplus::tomlplusplus
  nlohmann_json::nlohmann_json cholmod::cholmod ${HDF5_C_LIBRARIES} MPI::MPI_C OpenMP::OpenMP_CXX)
target_link_libraries(bdem_core PRIVATE petsc::petsc OpenSSL::Crypto)

add_executable(bdem app/main.cpp app/commands_solve.cpp app/commands_studies.cpp
  app/command_support.cpp app/Progress.cpp)
target_link_libraries(bdem PRIVATE bdem_core CLI11::CLI11)
target_compile_definitions(bdem PRIVATE BDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The binary lives at build/<preset>/bdem.
set_target_properties(bdem PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

enable_testing()
add_subdirectory(tests)
add_subdirectory(bench)
