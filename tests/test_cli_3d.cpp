// The 3D model through case files and the command line: packing.type = "cubic" with
// bonds.law = "dlsm". `bdem static` against the library's own solve of the same block (the pins
// only select the rigid motion, so the interior's strain is the same) and against the affine
// theory (Eq. 21-23); result.h5 in 3D; `bdem analyze` against Eq. 17 summed by hand over the
// block's bond counts; and every command that does not run in 3D refusing it (exit 2).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "reference/HyperElastic.hpp"
#include "reference/HyperElastic3d.hpp"
#include "solvers/CholmodSolver.hpp"
#include "statics/StaticSolve.hpp"
#include "tests/builders.hpp"
#include "tests/hdf5_read.hpp"
#include "tests/interior_fit.hpp"
#include "tests/run_bdem.hpp"

using namespace bdem;
namespace fs = std::filesystem;

namespace {

constexpr double kKn = 1e9, kD = 20, kU = 0.01;

std::string block_case(int nx, int ny, int nz, double r, const std::string& extra = "") {
  return "[packing]\ntype = \"cubic\"\nnx = " + std::to_string(nx) +
         "\nny = " + std::to_string(ny) + "\nnz = " + std::to_string(nz) +
         "\ndiameter = 20\n[bonds]\nlaw = \"dlsm\"\nkn = 1e9\nks_ratio = " + std::to_string(r) +
         "\n[test]\ntype = \"ucs\"\ndisplacement = 0.01\n" + extra;
}

class Cli3d : public h5read::ScratchFolderTest {
protected:
  Cli3d() : ScratchFolderTest("bdem_cli3d_") {}
  fs::path write_case(const std::string& name, const std::string& text) {
    const fs::path p = base_ / (name + ".toml");
    std::ofstream(p) << text;
    return p;
  }
  nlohmann::json run_static(const fs::path& c, const std::string& sets = "") {
    const fs::path out = base_ / ("out_" + c.stem().string() + std::to_string(runs_++));
    const bdem_test::CliRun r =
        bdem_test::run_bdem("static " + c.string() + " --out " + out.string() + " " + sets);
    EXPECT_EQ(r.status, 0) << r.output;
    last_out_ = out;
    std::ifstream in(out / "summary.json");
    if (!in) return {};
    return nlohmann::json::parse(in);
  }
  fs::path last_out_;
  int runs_ = 0;
};

// The library's solve of the block: the same lattice, law and platens, the rigid motions pinned
// as tests/test_dlsm_static.cpp does (two bottom corners), and the same interior fit.
struct LibraryReading {
  double nu_x, nu_z, E_fit;
};
LibraryReading library_ucs(int nx, int ny, int nz, double r) {
  Model m = test::cubic_dlsm_model(nx, ny, nz, r);
  test::add_ucs_walls(m, kKn, -kU, 1e-6);
  const DofMap dofs = test::pressed_cubic_dofs(m, nx, ny, nz);
  CholmodSolver solver("amd");
  const StaticResult s = solve_static(m, dofs, solver);
  const double L[3] = {nx * kD, ny * kD, nz * kD};
  const test::InteriorFit f = test::interior_fit(m.particles, s.u, L, s.reactions[1].normal);
  return {f.nu_x, f.nu_z, f.E_fit};
}

} // namespace

// bdem static on a 6 x 8 x 6 block: the interior's nu and E_fit are the library solve's (to
// rounding: the pins differ, the strain does not), x and z alike, and Eq. 23's to 0.02; ks < 0
// included (the DLSM's range of bonds.ks_ratio).
TEST_F(Cli3d, StaticUcsMatchesTheLibrarySolve) {
  for (const double r : {0.2, 0.0, -0.2}) {
    const nlohmann::json j = run_static(write_case("block", block_case(6, 8, 6, r)));
    ASSERT_FALSE(j.is_null());
    const LibraryReading lib = library_ucs(6, 8, 6, r);
    EXPECT_EQ(j["dimension"], 3);
    EXPECT_EQ(j["particles"], 6 * 8 * 6);
    EXPECT_EQ(j["bonds"], CubicPacking({6, 8, 6}).bond_count());
    EXPECT_NEAR(j["nu_fit"].get<double>(), lib.nu_x, 1e-9) << "r " << r;
    EXPECT_NEAR(j["nu_fit_z"].get<double>(), lib.nu_z, 1e-9) << "r " << r;
    EXPECT_NEAR(j["E_fit"].get<double>() / lib.E_fit, 1, 1e-9) << "r " << r;
    EXPECT_NEAR(j["affine_theory"]["nu"].get<double>(), affine_nu_3d(r), 1e-15);
    EXPECT_NEAR(j["nu_fit"].get<double>(), affine_nu_3d(r), 0.02) << "r " << r;
    // Eq. 29's points see the same field near the middle; Eq. 30's E includes the platens'
    // springs and the soft surface layers, so it reads below the interior's.
    EXPECT_NEAR(j["nu"].get<double>(), j["nu_fit"].get<double>(), 0.05) << "r " << r;
    EXPECT_LT(j["E"].get<double>(), j["E_fit"].get<double>());
    EXPECT_LT(j["residual"].get<double>(), 1e-10);
  }
}

// nu_fit against Eq. 23 as the block grows (ks = 0: nu = 1/4): the error shrinks.
TEST_F(Cli3d, StaticUcsTendsToEq23AsTheBlockGrows) {
  const fs::path c = write_case("grow", block_case(4, 6, 4, 0.5));
  double previous = INFINITY;
  for (const int n : {4, 6, 10}) {
    const std::string sets = "--set packing.nx=" + std::to_string(n) +
                             " --set packing.ny=" + std::to_string(n + 2) +
                             " --set packing.nz=" + std::to_string(n);
    const nlohmann::json j = run_static(c, sets);
    ASSERT_FALSE(j.is_null());
    const double error = std::abs(j["nu_fit"].get<double>() - affine_nu_3d(0.5));
    std::printf("n %d: nu_fit %.5f, Eq. 23 %.5f\n", n, j["nu_fit"].get<double>(),
                affine_nu_3d(0.5));
    EXPECT_LT(error, previous) << "n " << n;
    previous = error;
  }
}

// result.h5 and result.xdmf of a 3D run: positions x, y, z (the lattice's centres), the
// displacement with 3 components (the free z faces move out), XYZ geometry for ParaView.
TEST_F(Cli3d, ResultHoldsThreeDimensionalCoordinatesAndDisplacements) {
  const nlohmann::json j = run_static(write_case("h5", block_case(4, 5, 6, 0.2)));
  ASSERT_FALSE(j.is_null());
  const fs::path h5 = last_out_ / "result.h5";
  const h5read::H5 f(H5Fopen(h5.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  ASSERT_TRUE(f.ok()) << h5;
  const std::size_t n = 4 * 5 * 6;
  EXPECT_EQ(h5read::dims_of(f.get(), "/particles/position"), (std::vector<hsize_t>{n, 3}));
  EXPECT_EQ(h5read::dims_of(f.get(), "/solution/displacement"), (std::vector<hsize_t>{n, 3}));
  const auto pos = h5read::read_all<double>(f.get(), "/particles/position", H5T_NATIVE_DOUBLE);
  const auto u = h5read::read_all<double>(f.get(), "/solution/displacement_xyz", H5T_NATIVE_DOUBLE);
  ASSERT_EQ(pos.size(), 3 * n);
  ASSERT_EQ(u.size(), 3 * n);
  const CubicPacking lattice{4, 5, 6};
  double uz_low = 0, uz_high = 0;
  for (int iz = 0; iz < 6; ++iz)
    for (int iy = 0; iy < 5; ++iy)
      for (int ix = 0; ix < 4; ++ix) {
        const std::size_t k = lattice.id(ix, iy, iz);
        EXPECT_EQ(pos[3 * k], (ix + 0.5) * kD);
        EXPECT_EQ(pos[3 * k + 1], (iy + 0.5) * kD);
        EXPECT_EQ(pos[3 * k + 2], (iz + 0.5) * kD);
        if (iz == 0) uz_low += u[3 * k + 2];
        if (iz == 5) uz_high += u[3 * k + 2];
      }
  EXPECT_GT(uz_high - uz_low, 0) << "the pressed block widens along z";
  const std::string xdmf = h5read::slurp(last_out_ / "result.xdmf");
  EXPECT_HAS(xdmf, "GeometryType=\"XYZ\"");
  EXPECT_HAS(xdmf, "Dimensions=\"" + std::to_string(n) + " 3\"");
}

// test.plane = "strain": uz = 0 on every particle; the in-plane reading is that of
// nu / (1 - nu), and Eq. 31 gives back a 3D nu near Eq. 23 (and near the free block's).
TEST_F(Cli3d, PlaneStrainHoldsUzAndEq31GivesBackTheMaterialsNu) {
  const fs::path c = write_case("strain", block_case(6, 8, 6, 0.2, "plane = \"strain\"\n"));
  const nlohmann::json j = run_static(c);
  ASSERT_FALSE(j.is_null());
  EXPECT_EQ(j["plane"], "strain");
  EXPECT_EQ(j["dofs"], 6 * 8 * 6 * 2 - 1);
  const h5read::H5 f(H5Fopen((last_out_ / "result.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT),
                     H5Fclose);
  ASSERT_TRUE(f.ok());
  const auto u = h5read::read_all<double>(f.get(), "/solution/displacement", H5T_NATIVE_DOUBLE);
  for (std::size_t k = 2; k < u.size(); k += 3)
    ASSERT_EQ(u[k], 0.0) << "particle " << k / 3;
  EXPECT_EQ(j["fit_strain"][2].get<double>(), 0.0);
  const double nu = j["nu_fit"].get<double>(), nu3 = j["material"]["nu_fit"].get<double>();
  EXPECT_NEAR(nu3, nu / (1 + nu), 1e-15);
  EXPECT_GT(nu, nu3) << "the held z faces raise the in-plane reading";
  EXPECT_NEAR(nu3, affine_nu_3d(0.2), 0.02);
  const nlohmann::json free = run_static(c, "--set test.plane=stress");
  EXPECT_NEAR(nu3, free["nu_fit"].get<double>(), 0.02);
}

// bdem analyze: Eq. 17 over the block's bonds, C_1111 by hand from the bond counts (face bonds
// along x carry kn d^2, each diagonal with an x component d^2 (kn + ks) / 2), alpha likewise,
// the isotropic part's nu Eq. 23's; alpha tends to 15 / d.
TEST_F(Cli3d, AnalyzeGivesTheLatticesAffineTensor) {
  const int nx = 5, ny = 6, nz = 7;
  const double r = 0.3, ks = r * kKn;
  const fs::path c = write_case("analyze", block_case(nx, ny, nz, r));
  const fs::path out = base_ / "analyze_out";
  const bdem_test::CliRun run =
      bdem_test::run_bdem("analyze " + c.string() + " --out " + out.string());
  ASSERT_EQ(run.status, 0) << run.output;
  EXPECT_HAS(run.output, "Eq. 23");
  std::ifstream in(out / "analysis.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  const double V = nx * ny * nz * kD * kD * kD;
  const double faces = (nx - 1.0) * ny * nz + nx * (ny - 1.0) * nz + nx * ny * (nz - 1.0);
  const double diagonals =
      2 * ((nx - 1.0) * (ny - 1) * nz + nx * (ny - 1.0) * (nz - 1) + (nx - 1.0) * ny * (nz - 1));
  EXPECT_NEAR(j["alpha"].get<double>() * V / (kD * kD), faces + 2 * diagonals, 1e-6);
  const double x_diagonals = 2 * ((nx - 1.0) * (ny - 1) * nz + (nx - 1.0) * ny * (nz - 1));
  const double c1111 =
      ((nx - 1.0) * ny * nz * kKn * kD * kD + x_diagonals * kD * kD * (kKn + ks) / 2) / V;
  EXPECT_NEAR(j["C"][0][0].get<double>() / c1111, 1, 1e-12);
  EXPECT_NEAR(j["isotropic"]["nu"].get<double>(), affine_nu_3d(r), 1e-12);
  EXPECT_NEAR(j["closed_form"]["lattice_alpha"].get<double>(), 15 / kD, 1e-15);
  EXPECT_LT(j["alpha"].get<double>(), 15 / kD);
  EXPECT_GT(j["alpha"].get<double>(), 0.6 * 15 / kD);
}

// What does not run in 3D yet says so and exits 2; so do the mismatched laws and packings and
// the keys that mean nothing for the cubic lattice. A block too thin for the interior's fit is
// no reading (exit 3, as the 2D UCS's).
TEST_F(Cli3d, WhatDoesNotRunIn3dRefusesIt) {
  const fs::path c = write_case("refuse", block_case(3, 4, 3, 0.2));
  const fs::path tri = write_case("tri", "[packing]\nN = 4\n[bonds]\nlaw = \"dlsm\"\n");
  const std::string out = " --out " + (base_ / "refused").string();
  struct Refusal {
    std::string args, says;
  };
  const std::vector<Refusal> cases = {
      {"sweep " + c.string() + " --vary bonds.kn=1e9,2e9 --no-plot", "bdem sweep does not run"},
      {"compare " + c.string() + " --no-plot", "bdem compare needs a boundary value problem"},
      {"compare " + c.string() + " --set test.type=punch --no-plot",
       "the punch of a 3D model runs in plane strain only"},
      {"strength " + c.string() + " --set bonds.tensile_strength=1e6", "bdem strength does not"},
      {"static " + c.string() + " --set test.type=punch", "test.plane = \"stress\": the punch"},
      {"static " + c.string() + " --set test.type=brazilian", "test.type = \"brazilian\" does not"},
      {"explicit " + c.string() + " --set test.type=cutting", "test.type = \"cutting\" does not"},
      {"crosscheck " + c.string() + " --set test.type=punch --set test.plane=strain",
       "bdem crosscheck with test.type = \"punch\" does not"},
      {"explicit " + c.string() + " --set test.type=punch --set test.plane=strain",
       "bdem explicit with test.type = \"punch\" does not"},
      {"static " + c.string() + " --set bonds.law=bonded_disk",
       "bonds.law = \"bonded_disk\" is a law of 2D particles, and packing.type = \"cubic\""},
      {"static " + tri.string(),
       "bonds.law = \"dlsm\" is a law of 3D particles, and packing.type = \"triangle\""},
      {"static " + c.string() + " --set packing.N=5", "packing.N is only for packing.type other"},
      {"static " + c.string() + " --set bonds.gap=1", "bonds.gap is only for packing.type other"},
      {"static " + tri.string() + " --set packing.nx=5", "packing.nx is only for packing.type = "},
      {"static " + tri.string() + " --set bonds.law=bonded_disk --set test.plane=strain",
       "test.plane = \"strain\" is for the UCS or the punch of a 3D model"},
      {"static " + c.string() + " --set bonds.floppy=zero", "bonds.floppy = \"zero\" is for 2D"},
      {"static " + tri.string() + " --set bonds.law=bonded_disk --set bonds.ks_ratio=-0.1",
       "bonds.ks_ratio: must be >= 0 for bonds.law = \"bonded_disk\""},
      {"static " + c.string() + " --set bonds.ks_ratio=-0.7", "bonds.ks_ratio: must be >"},
  };
  for (const Refusal& x : cases) {
    const bdem_test::CliRun r = bdem_test::run_bdem(x.args + out);
    EXPECT_EQ(r.status, 2) << x.args << "\n" << r.output;
    EXPECT_HAS(r.output, x.says);
  }
  const bdem_test::CliRun thin = bdem_test::run_bdem("static " + c.string() + out);
  EXPECT_EQ(thin.status, 3) << thin.output;
  EXPECT_HAS(thin.output, "too few particles to fit a 3D strain");
  // Below about ks/kn = -0.55 a free block is not positive definite (docs/dlsm.md): no answer.
  // (Its diagnosis, and so its exit status, is the non-definite detection's, issue 18.)
  const bdem_test::CliRun unstable =
      bdem_test::run_bdem("static " + c.string() +
                          " --set bonds.ks_ratio=-0.6 --set packing.nx=4 --set packing.ny=6 "
                          "--set packing.nz=4" +
                          out);
  EXPECT_NE(unstable.status, 0) << unstable.output;
  EXPECT_HAS(unstable.output, "not positive definite");
}

// The shipped 3D case runs with the commands its header names, and its interior reads Eq. 23's
// nu to 0.005 (8 x 10 x 8, ks/kn = 0.2).
TEST_F(Cli3d, ShippedCaseRunsWithItsCommands) {
  const std::string shipped = std::string(BDEM_SOURCE_DIR) + "/cases/dlsm_ucs.toml";
  const nlohmann::json j = run_static(shipped);
  ASSERT_FALSE(j.is_null());
  EXPECT_NEAR(j["nu_fit"].get<double>(), affine_nu_3d(0.2), 0.005);
  EXPECT_EQ(j["case"], "dlsm_ucs");
  const nlohmann::json strain = run_static(shipped, "--set test.plane=strain");
  EXPECT_NEAR(strain["material"]["nu"].get<double>(), affine_nu_3d(0.2), 0.005);
  const bdem_test::CliRun a =
      bdem_test::run_bdem("analyze " + shipped + " --out " + (base_ / "analyze").string());
  EXPECT_EQ(a.status, 0) << a.output;
  const bdem_test::CliRun x = bdem_test::run_bdem("crosscheck " + shipped + " --quiet --out " +
                                                  (base_ / "crosscheck").string());
  EXPECT_EQ(x.status, 0) << x.output;
  EXPECT_HAS(x.output, "AGREE");
  std::printf("%s", x.output.c_str());
}

// solver.type = "petsc" (CG + GAMG with the 6 rigid modes of 3D) on the shipped block: the
// readings of the direct solve, to the Krylov tolerance.
TEST_F(Cli3d, PetscGivesTheCholmodReadings) {
  const std::string shipped = std::string(BDEM_SOURCE_DIR) + "/cases/dlsm_ucs.toml";
  const nlohmann::json direct = run_static(shipped);
  const nlohmann::json krylov = run_static(shipped, "--set solver.type=petsc");
  ASSERT_FALSE(direct.is_null());
  ASSERT_FALSE(krylov.is_null());
  EXPECT_EQ(krylov["solver"], "petsc");
  EXPECT_GT(krylov["iterations"].get<int>(), 0);
  for (const char* k : {"nu", "nu_fit", "E_fit", "top_wall_force"})
    EXPECT_NEAR(krylov[k].get<double>() / direct[k].get<double>(), 1, 1e-6) << k;
}

namespace {
// The pair reading of Eq. 28 (bonds.dlsm_shear = "pair", a non-symmetric K) through bdem static:
// UMFPACK's LU solves it, and its reading is the library's pair solve (statics/nonsymmetric_solve)
// on the same block; a backend of symmetric systems is refused by key.
TEST_F(Cli3d, PairReadingIsSolvedByUmfpack) {
  const fs::path c = write_case("pair", block_case(6, 8, 6, 0.2, "") + "");
  const nlohmann::json j = run_static(c, "--set bonds.dlsm_shear=pair");
  ASSERT_FALSE(j.is_null());
  EXPECT_EQ(j["solver"], "umfpack");
  EXPECT_LT(j["residual"].get<double>(), 1e-10);
  const nlohmann::json e = run_static(c);
  // The readings differ a little from the energy reading's (docs/dlsm.md: 0.19247 and 0.19074 at
  // n = 6, ks/kn = 0.2) and are both near Eq. 23.
  EXPECT_NE(j["nu_fit"].get<double>(), e["nu_fit"].get<double>());
  EXPECT_NEAR(j["nu_fit"].get<double>(), affine_nu_3d(0.2), 0.01);
  EXPECT_NEAR(j["nu_fit"].get<double>(), 0.19247, 1e-4);
  const bdem_test::CliRun petsc = bdem_test::run_bdem(
      "static " + c.string() + " --set bonds.dlsm_shear=pair --set solver.type=petsc --out " +
      (base_ / "pair_petsc").string());
  EXPECT_EQ(petsc.status, 2) << petsc.output;
  EXPECT_NE(petsc.output.find("bonds.dlsm_shear"), std::string::npos) << petsc.output;
}
} // namespace

// packing.type = "file" with x, y, z, r rows: the 6 x 8 x 6 lattice written to a CSV (and the
// cubic run's result.h5) and read back, bonded by Eq. 12 at bonds.gap = d / 2 (between the edge
// diagonal's (sqrt 2 - 1) d and the body diagonal's (sqrt 3 - 1) d), is the cubic packing's model:
// the same bonds and readings. A file of the other dimension than the law's, and bonds.target_cn,
// are refused by key.
TEST_F(Cli3d, FilePackingOfSpheresReadsTheLatticeBack) {
  const CubicPacking lattice{6, 8, 6};
  const Particles p = lattice.build();
  const fs::path csv = base_ / "lattice.csv";
  {
    std::ofstream out(csv);
    out.precision(17);
    out << "x,y,z,r\n";
    for (std::size_t k = 0; k < p.size(); ++k)
      out << p.x[k] << "," << p.y[k] << "," << p.z[k] << "," << p.radius[k] << "\n";
  }
  const std::string from_file =
      "[packing]\ntype = \"file\"\nfile = \"" + csv.string() +
      "\"\n[bonds]\nlaw = \"dlsm\"\nkn = 1e9\nks_ratio = 0.2\ngap = 10\n[test]\ntype = "
      "\"ucs\"\ndisplacement = 0.01\n";
  const nlohmann::json f = run_static(write_case("from_file", from_file));
  const nlohmann::json c = run_static(write_case("cubic", block_case(6, 8, 6, 0.2)));
  // The cubic run's own result.h5 (/particles/position n x 3) as the packing file.
  std::string from_h5 = from_file;
  from_h5.replace(from_h5.find(csv.string()), csv.string().size(),
                  (last_out_ / "result.h5").string());
  const nlohmann::json h = run_static(write_case("from_h5", from_h5));
  ASSERT_FALSE(f.is_null());
  ASSERT_FALSE(c.is_null());
  ASSERT_FALSE(h.is_null());
  for (const nlohmann::json* read : {&f, &h}) {
    EXPECT_EQ((*read)["dimension"], 3);
    EXPECT_EQ((*read)["bonds"], c["bonds"]);
    EXPECT_EQ((*read)["measuring_points"], c["measuring_points"]);
    for (const char* k : {"nu", "E", "nu_fit", "nu_fit_z", "E_fit", "top_wall_force"})
      EXPECT_NEAR((*read)[k].get<double>() / c[k].get<double>(), 1, 1e-9) << k;
    EXPECT_FALSE(read->contains("affine_theory")); // the lattice's theory is the cubic packing's
  }
  const std::string out = " --out " + (base_ / "refused").string();
  std::string by_cn = from_file;
  by_cn.replace(by_cn.find("gap = 10"), 8, "target_cn = 14");
  const fs::path disks = base_ / "disks.csv";
  std::ofstream(disks) << "0,0,1\n2,0,1\n0,2,1\n";
  struct Refusal {
    std::string args, says;
  };
  const std::vector<Refusal> cases = {
      {"static " + write_case("t", by_cn).string(), "bonds.target_cn finds dGap among disks"},
      {"static " + write_case("d", from_file).string() + " --set packing.file=" + disks.string(),
       "holds disks (x, y, r rows), and bonds.law = \"dlsm\" is a law of 3D particles"},
      {"static " + write_case("s", from_file).string() + " --set bonds.law=bonded_disk",
       "holds spheres (x, y, z, r rows), and bonds.law = \"bonded_disk\" is a law of 2D"},
      {"analyze " + write_case("a", from_file).string(), "it takes packing.type = \"cubic\""},
      {"sweep " + write_case("w", from_file).string() + " --vary bonds.kn=1e9,2e9 --no-plot",
       "bdem sweep does not run on one yet"},
  };
  for (const Refusal& x : cases) {
    const bdem_test::CliRun r = bdem_test::run_bdem(x.args + out);
    EXPECT_EQ(r.status, 2) << x.args << "\n" << r.output;
    EXPECT_HAS(r.output, x.says);
  }
}

// solver.operator = "matrix-free" (PETSc CG on the law's action, preconditioned on the pairwise
// stand-in): the readings of CHOLMOD's solve of the assembled K, both signs of ks, its residuals
// by the operator and by the interactions' action; refused by key with CHOLMOD, the pair reading
// and a 2D law.
TEST_F(Cli3d, MatrixFreeGivesTheCholmodReadings) {
  for (const double r : {0.2, -0.2}) {
    const fs::path c = write_case("mf" + std::to_string(r > 0), block_case(6, 8, 6, r));
    const nlohmann::json direct = run_static(c);
    const nlohmann::json mf =
        run_static(c, "--set solver.type=petsc --set solver.operator=matrix-free");
    ASSERT_FALSE(direct.is_null());
    ASSERT_FALSE(mf.is_null());
    EXPECT_EQ(mf["solver"], "petsc");
    EXPECT_EQ(mf["operator"], "matrix-free");
    EXPECT_FALSE(direct.contains("operator"));
    EXPECT_GT(mf["iterations"].get<int>(), 0);
    EXPECT_LT(mf["residual"].get<double>(), 1e-10);
    EXPECT_LT(mf["force_residual"].get<double>(), 1e-9);
    for (const char* k : {"nu", "nu_fit", "nu_fit_z", "E", "E_fit", "top_wall_force"})
      EXPECT_NEAR(mf[k].get<double>() / direct[k].get<double>(), 1, 1e-8) << k << " r " << r;
  }
  const fs::path c = write_case("mf_refused", block_case(4, 6, 4, 0.2));
  for (const std::string sets :
       {"--set solver.operator=matrix-free",
        "--set solver.type=petsc --set solver.operator=matrix-free --set bonds.dlsm_shear=pair"}) {
    const bdem_test::CliRun run = bdem_test::run_bdem("static " + c.string() + " " + sets +
                                                      " --out " + (base_ / "mf_refused").string());
    EXPECT_EQ(run.status, 2) << sets << "\n" << run.output;
    EXPECT_NE(run.output.find(sets.find("pair") != std::string::npos ? "bonds.dlsm_shear"
                                                                     : "solver.operator"),
              std::string::npos)
        << run.output;
  }
  const std::string disks = std::string(BDEM_SOURCE_DIR) + "/cases/ucs_t20.toml";
  const bdem_test::CliRun two_d = bdem_test::run_bdem(
      "static " + disks + " --set solver.type=petsc --set solver.operator=matrix-free --out " +
      (base_ / "mf_2d").string());
  EXPECT_EQ(two_d.status, 2) << two_d.output;
  EXPECT_NE(two_d.output.find("solver.operator"), std::string::npos) << two_d.output;
}
