// The 3D DLSM's studies through the command line: `bdem calibrate` on a cubic-lattice case (the
// closed form of Eq. 21-23 and its check solve), the punch problem in plane strain (Sec. 3.3.2,
// Fig. 15) by `bdem static`, and `bdem compare` of that punch against the plane-strain FEM.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "model/CubicPacking.hpp"
#include "reference/HyperElastic.hpp"
#include "tests/hdf5_read.hpp"
#include "tests/run_bdem.hpp"

using namespace bdem;
namespace fs = std::filesystem;

namespace {

constexpr double kD = 20;

std::string ucs_block(int nx, int ny, int nz, double r) {
  return "[packing]\ntype = \"cubic\"\nnx = " + std::to_string(nx) +
         "\nny = " + std::to_string(ny) + "\nnz = " + std::to_string(nz) +
         "\ndiameter = 20\n[bonds]\nlaw = \"dlsm\"\nkn = 1e9\nks_ratio = " + std::to_string(r) +
         "\n[test]\ntype = \"ucs\"\ndisplacement = 0.01\n";
}

// The punch of Sec. 3.2.2 scaled to an n x n x nz block: the punch a fifth of the width wide,
// the left and bottom faces on frictionless walls, uz = 0 on every particle.
std::string punch_block(int n, int nz, double r) {
  return "[packing]\ntype = \"cubic\"\nnx = " + std::to_string(n) + "\nny = " + std::to_string(n) +
         "\nnz = " + std::to_string(nz) +
         "\ndiameter = 20\n[bonds]\nlaw = \"dlsm\"\nkn = 1e9\nks_ratio = " + std::to_string(r) +
         "\n[test]\ntype = \"punch\"\nplane = \"strain\"\ndisplacement = 0.01\npunch_width = " +
         std::to_string(0.2 * n * kD) +
         "\nsupports = [\"left\", \"bottom\"]\n[fem]\nelement = \"q9\"\nplane = \"strain\"\n";
}

nlohmann::json read_json(const fs::path& p) {
  std::ifstream in(p);
  if (!in) return {};
  return nlohmann::json::parse(in);
}

class Cli3dStudies : public h5read::ScratchFolderTest {
protected:
  Cli3dStudies() : ScratchFolderTest("bdem_cli3d_studies_") {}
  fs::path write_case(const std::string& name, const std::string& text) {
    const fs::path p = base_ / (name + ".toml");
    std::ofstream(p) << text;
    return p;
  }
  // `bdem COMMAND CASE --out DIR ARGS`: exit 0 expected; DIR.
  fs::path run_ok(const std::string& command, const fs::path& c, const std::string& args = "") {
    const fs::path out = base_ / ("out" + std::to_string(runs_++));
    const bdem_test::CliRun r =
        bdem_test::run_bdem(command + " " + c.string() + " --out " + out.string() + " " + args);
    EXPECT_EQ(r.status, 0) << r.output;
    output_ = r.output;
    return out;
  }
  std::string output_;
  int runs_ = 0;
};

} // namespace

// nu = 0.25 is ks = 0 by Eq. 23 (exactly), and Eq. 21 then gives kn = 6 E / alpha with the
// infinite lattice's alpha = 15 / d. The check solve's interior reads the target nu to 0.005 and
// E to the block's surface softening (E_fit / E = 1 - c / n, c about 0.66: docs/dlsm.md); the
// calibrated case file, run again, gives the same readings. A negative ks/kn (nu = 0.3) is Eq. 23
// inverted too, and the check's affine theory (computed independently from ks/kn) is the target.
TEST_F(Cli3dStudies, CalibrateIsTheClosedFormWithACheckSolve) {
  const fs::path c = write_case("cal", ucs_block(8, 10, 8, 0.4));
  const double E = 3e10, alpha = 15 / kD;
  const fs::path out = run_ok("calibrate", c, "--E 3e10 --nu 0.25");
  EXPECT_HAS(output_, "closed form");
  const nlohmann::json j = read_json(out / "calibration.json");
  ASSERT_FALSE(j.is_null()) << output_;
  EXPECT_EQ(j["ks_ratio"].get<double>(), 0.0);
  EXPECT_NEAR(j["kn"].get<double>() / (6 * E / alpha), 1, 1e-14);
  EXPECT_NEAR(j["alpha"].get<double>(), alpha, 1e-15);
  const auto& k = j["check"];
  EXPECT_NEAR(k["nu_fit"].get<double>(), 0.25, 0.005);
  EXPECT_GT(k["E_fit_over_target"].get<double>(), 0.85);
  EXPECT_LT(k["E_fit_over_target"].get<double>(), 1.0);
  EXPECT_NEAR(k["affine_theory"]["E"].get<double>() / E, 1, 1e-12);
  // The written case is the calibrated one.
  const fs::path again = run_ok("static", out / "cal_calibrated.toml");
  const nlohmann::json s = read_json(again / "summary.json");
  ASSERT_FALSE(s.is_null()) << output_;
  EXPECT_EQ(s["nu_fit"].get<double>(), k["nu_fit"].get<double>());
  EXPECT_EQ(s["E_fit"].get<double>(), k["E_fit"].get<double>());

  const fs::path out3 = run_ok("calibrate", c, "--E 3e10 --nu 0.3");
  const nlohmann::json j3 = read_json(out3 / "calibration.json");
  ASSERT_FALSE(j3.is_null()) << output_;
  EXPECT_NEAR(j3["ks_ratio"].get<double>(), (1 - 1.2) / 1.3, 1e-15);
  EXPECT_NEAR(j3["check"]["affine_theory"]["nu"].get<double>(), 0.3, 1e-14);
  EXPECT_NEAR(j3["check"]["affine_theory"]["E"].get<double>() / E, 1, 1e-12);
  EXPECT_NEAR(j3["check"]["nu_fit"].get<double>(), 0.3, 0.02);
}

// nu outside the lattice's reach (ks/kn in (-2/3, 1000]: nu < 1/2 and nu >= nu(1000)) and the 2D
// search's options are refused (exit 2); a reachable nu whose ks/kn makes the free block
// unstable (nu = 0.47: ks/kn = -0.599) has no check: the solve says the block is not stable.
TEST_F(Cli3dStudies, CalibrateRefusesWhatTheLatticeCannotReach) {
  const fs::path c = write_case("calr", ucs_block(4, 6, 4, 0.2));
  const std::string out = " --out " + (base_ / "refused").string();
  struct Refusal {
    std::string args, says;
  };
  const std::vector<Refusal> cases = {
      {"--E 1e9 --nu 0.5", "out of the DLSM's reach"},
      {"--E 1e9 --nu 0.6", "nu in [-0.995020, 0.5)"},
      {"--E 1e9 --nu -0.996", "ks/kn in (-2/3, 1000]"},
      {"--E 0 --nu 0.2", "--E must be a positive modulus"},
      {"--E 1e9 --nu 0.2 --plane strain", "--plane strain is for a 2D model's targets"},
      {"--E 1e9 --nu 0.2 --poisson fit", "--modulus and --poisson choose the 2D search's"},
      {"--E 1e9 --nu 0.2 --set test.type=punch --set test.plane=strain",
       "the punch test runs with bdem static and bdem compare"},
  };
  for (const Refusal& x : cases) {
    const bdem_test::CliRun r = bdem_test::run_bdem("calibrate " + c.string() + " " + x.args + out);
    EXPECT_EQ(r.status, 2) << x.args << "\n" << r.output;
    EXPECT_HAS(r.output, x.says);
  }
  const bdem_test::CliRun unstable =
      bdem_test::run_bdem("calibrate " + c.string() + " --E 1e9 --nu 0.47" + out);
  EXPECT_EQ(unstable.status, 3) << unstable.output;
  EXPECT_HAS(unstable.output, "not positive definite");
}

// Fig. 14's size series (docs/validation.md): the plane-stress UCS of an n x n x n/5 slab reads
// an in-plane nu above Eq. 23 by c / n (the free z faces, a share 2 / nz of its layers, have fewer
// bonds), c = 0.87 and 0.85 at n = 10 and 20 for ks = 0, 1.40 for ks/kn = -0.2: so the slab
// converges to the lattice's affine theory at that rate, and its error doubles as n halves.
TEST_F(Cli3dStudies, SlabReadsEq23PlusConstantOverN) {
  for (const double r : {0.0, -0.2}) {
    double scaled[2] = {0, 0};
    for (int s = 0; s < 2; ++s) {
      const int n = 10 * (s + 1);
      const fs::path out = run_ok("static", write_case("slab", ucs_block(n, n, n / 5, r)));
      const nlohmann::json j = read_json(out / "summary.json");
      ASSERT_FALSE(j.is_null()) << output_;
      scaled[s] = n * (j["nu_fit"].get<double>() - affine_nu_3d(r));
    }
    EXPECT_GT(scaled[0], 0.5) << r;
    EXPECT_NEAR(scaled[1] / scaled[0], 1, 0.05) << r << ": " << scaled[0] << ", " << scaled[1];
  }
}

// The punch on a 20 x 20 x 2 block in plane strain: uz = 0 on every particle, and the block is
// symmetric about its mid-depth plane, so its two layers move alike (to round-off); the punch
// pushes back and sinks in.
TEST_F(Cli3dStudies, PunchInPlaneStrainMovesBothLayersAlike) {
  const fs::path c = write_case("punch", punch_block(20, 2, 0.1));
  const fs::path out = run_ok("static", c);
  EXPECT_HAS(output_, "plane strain (uz = 0 on every particle)");
  const nlohmann::json s = read_json(out / "summary.json");
  ASSERT_FALSE(s.is_null()) << output_;
  EXPECT_EQ(s["dimension"], 3);
  EXPECT_GT(s["punch_force"].get<double>(), 0);
  EXPECT_NEAR(s["punch_force_per_depth"].get<double>() * s["depth"].get<double>(),
              s["punch_force"].get<double>(), 1e-9 * s["punch_force"].get<double>());
  EXPECT_GT(s["punch_mean_settlement"].get<double>(), 0);
  EXPECT_LT(s["punch_mean_settlement"].get<double>(), 0.01 * (1 + 1e-9));
  const fs::path h5 = out / "result.h5";
  const h5read::H5 f(H5Fopen(h5.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  ASSERT_TRUE(f.ok()) << h5;
  const auto u = h5read::read_all<double>(f.get(), "/solution/displacement_xyz", H5T_NATIVE_DOUBLE);
  const CubicPacking lattice{20, 20, 2};
  ASSERT_EQ(u.size(), 3u * 800);
  double umax = 0, diff = 0;
  for (int iy = 0; iy < 20; ++iy)
    for (int ix = 0; ix < 20; ++ix) {
      const std::size_t a = lattice.id(ix, iy, 0), b = lattice.id(ix, iy, 1);
      for (int k = 0; k < 2; ++k) {
        umax = std::max(umax, std::abs(u[3 * a + k]));
        diff = std::max(diff, std::abs(u[3 * a + k] - u[3 * b + k]));
      }
      EXPECT_EQ(u[3 * a + 2], 0.0);
      EXPECT_EQ(u[3 * b + 2], 0.0);
    }
  EXPECT_GT(umax, 0.005);
  EXPECT_LT(diff, 1e-9 * umax);
}

// `bdem compare` of the DLSM punch: the UCS of the same block in plane strain gives the in-plane
// nu' and Eq. 31 hands the FEM the 3D nu = nu' / (1 + nu'). Independently: a two-layer block with
// ks = 0 and uz = 0 is a central-force lattice whose uniform in-plane strain is an equilibrium,
// with half the infinite lattice's xz and yz diagonals, so its in-plane tensor per site is
// C_xxxx = 2.5 kn / d (face 1, xy diagonals 1, xz diagonals 0.5) and C_xxyy = kn / d: nu' = 0.4,
// and the FEM's 3D nu is 2/7 (not Eq. 23's 0.25, nor the in-plane 0.4). The FEM with those
// constants then follows the lattice along the measure lines (to 14% on this 20 x 20 block, 8% at
// 40 x 40, 4.5% at 100 x 100: docs/dlsm.md).
TEST_F(Cli3dStudies, CompareHandsThePlaneStrainFemTheThreeDimensionalConstants) {
  const fs::path c = write_case("cmp", punch_block(20, 2, 0.0));
  const fs::path out = run_ok("compare", c, "--no-plot");
  const nlohmann::json s = read_json(out / "summary.json");
  ASSERT_FALSE(s.is_null()) << output_;
  const auto& k = s["constants"];
  const double nu_ucs = k["nu_ucs"].get<double>(), fem_nu = k["fem_nu"].get<double>();
  const double E_ucs = k["E_ucs"].get<double>();
  EXPECT_NEAR(nu_ucs, 0.4, 0.01);
  EXPECT_NEAR(fem_nu, nu_ucs / (1 + nu_ucs), 1e-14);
  EXPECT_NEAR(fem_nu, 2.0 / 7, 0.005);
  EXPECT_NEAR(k["fem_E"].get<double>() / (E_ucs * (1 + 2 * nu_ucs) / std::pow(1 + nu_ucs, 2)), 1,
              1e-14);
  for (const auto& l : s["lines"]) {
    EXPECT_LT(l["rel_l2_uy"].get<double>(), 0.2) << l["line"];
    EXPECT_EQ(l["points"].get<int>(), 20) << l["line"]; // one row of the middle layer
  }
  EXPECT_NEAR(s["punch_force"]["dem_over_fem"].get<double>(), 1, 0.2);

  const bdem_test::CliRun stress =
      bdem_test::run_bdem("compare " + c.string() + " --set fem.plane=stress --no-plot --out " +
                          (base_ / "x").string());
  EXPECT_EQ(stress.status, 2) << stress.output;
  EXPECT_HAS(stress.output, "compares with the plane-strain FEM only");
}
