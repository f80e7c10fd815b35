// Strength tests driven past the peak (drivers/StrengthTest, drivers/run_strength): the UCS's
// secant modulus is the static solver's E of the same specimen, strengths scale with the bonds'
// strengths, the Brazilian disk splits along its loaded diameter in tension, the energy books
// close, and bad requests are refused.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "drivers/StrengthTest.hpp"
#include "drivers/build_model.hpp"
#include "drivers/run_case.hpp"
#include "drivers/run_strength.hpp"
#include "io/CaseFile.hpp"
#include "tests/builders.hpp"

using namespace bdem;

namespace {

// 80 m x 160 m, radii in [2, 4] m: about 360 disks; the platen speed gives the strain rate of
// cases/ucs_failure.toml.
std::string material(const std::string& test, double strength_scale = 1,
                     const std::string& test_keys = "") {
  return test::rock_case(80, 160) +
         "ks_ratio = 0.2\ndwr = 0.5\ntensile_strength = " + std::to_string(2e6 * strength_scale) +
         "\ncohesion = " + std::to_string(4e6 * strength_scale) +
         "\nfriction_angle = 30.0\n[test]\ntype = \"" + test +
         "\"\nvelocity = " + std::to_string(0.01 * strength_scale) + "\n" + test_keys +
         "[explicit]\ndamping = 0.7\n";
}

} // namespace

TEST(Strength, UcsFailsPastItsPeakWithTheStaticSolversModulus) {
  const CaseConfig c = parse_case(material("ucs_failure"), "ucs.toml");
  const StrengthRun run = run_strength_case(c, {});
  const auto& j = run.summary;
  const auto& st = j.at("strength");
  EXPECT_EQ(j.at("stopped_by"), "post_peak") << j.dump();
  EXPECT_GT(st.at("broken_at_peak").get<std::size_t>(), 0u);
  EXPECT_GT(j.at("broken_bonds").get<std::size_t>(), st.at("broken_at_peak").get<std::size_t>())
      << "the stress fell because bonds went on breaking";
  // The secant modulus at half the peak is the elastic one the implicit solver finds for the
  // same specimen, up to how the ends meet the platens: Eq. 30's bilateral walls hold the disks
  // that touch them at the start (E lower), the platens at half the peak have taken up more of
  // the rough ends; the central strain fit is free of ends but of the rough ends' softening.
  // (On cases/ucs_failure.toml's 2,200 disks: E50 9.14e8, E 8.88e8, E_fit 9.30e8 Pa.)
  CaseConfig elastic = c;
  elastic.test.type = "ucs";
  const StaticRun s = run_static_case(elastic, "");
  const double e50 = st.at("E50").get<double>();
  EXPECT_NEAR(e50 / s.measures.E, 1.0, 0.15) << e50 << " vs " << s.measures.E;
  EXPECT_NEAR(e50 / s.measures.E_fit, 1.0, 0.15) << e50 << " vs " << s.measures.E_fit;
  EXPECT_GT(e50, s.measures.E) << "the platens have taken up more of the ends than the walls";
  // Peak strain and stress agree with that modulus, past the linear part (damage softens).
  const double peak = st.at("peak_stress").get<double>();
  EXPECT_GT(st.at("strain_at_peak").get<double>(), peak / s.measures.E);
  const auto& e = j.at("energy");
  EXPECT_LT(std::abs(e.at("unaccounted").get<double>()), 0.02 * e.at("wall_work").get<double>())
      << e.dump();
}

TEST(Strength, StrengthsScaleWithTheBondsStrengths) {
  // A linear elastic-brittle law with friction has no strength scale of its own: doubling the
  // bonds' strengths (and the platen speed, so the strain rate per unit of peak strain stays)
  // doubles the peak stress and the peak strain, up to the geometric nonlinearity and the
  // dynamics: the first break (crack initiation) to the step, the peak, after a few hundred
  // breaks each changing the path the next takes, to a few percent.
  const StrengthRun a = run_strength_case(parse_case(material("ucs_failure"), "a.toml"), {});
  const StrengthRun b = run_strength_case(parse_case(material("ucs_failure", 2), "b.toml"), {});
  const auto& sa = a.summary.at("strength");
  const auto& sb = b.summary.at("strength");
  EXPECT_NEAR(sb.at("first_break_stress").get<double>() / sa.at("first_break_stress").get<double>(),
              2.0, 0.02);
  EXPECT_NEAR(sb.at("first_break_strain").get<double>() / sa.at("first_break_strain").get<double>(),
              2.0, 0.02);
  EXPECT_NEAR(b.peak_stress / a.peak_stress, 2.0, 0.1);
}

TEST(Strength, BrazilianDiskSplitsAlongItsLoadedDiameterInTension) {
  const CaseConfig c = parse_case(material("brazilian"), "bz.toml");
  const StrengthRun run = run_strength_case(c, {});
  const auto& j = run.summary;
  const auto& st = j.at("strength");
  EXPECT_EQ(j.at("stopped_by"), "post_peak") << j.dump();
  EXPECT_EQ(st.at("platen_friction").get<double>(), 0.5);
  const double D = st.at("diameter").get<double>();
  EXPECT_NEAR(D, 80.0, 8.0) << "the largest disk in the packing's box, 80 m wide";
  const Particles& P = run.model.particles;
  const Bounds b = disk_bounds(P);
  const double cx = 0.5 * (b.xmin + b.xmax);
  // The elastic disk's tension 2F/(pi D) acts across the loaded (vertical) diameter: the bonds
  // break there, mostly in tension, and the crack runs through the middle band of the disk.
  EXPECT_GT(st.at("broken_tension").get<std::size_t>(),
            3 * st.at("broken_shear").get<std::size_t>());
  std::size_t broken = 0, central = 0;
  double horizontal = 0;
  const auto& B = run.model.bonds;
  for (std::size_t k = 0; k < B.size(); ++k) {
    if (run.broken[k] == BondBreak::none) continue;
    const double x = 0.5 * (P.x[B.i[k]] + P.x[B.j[k]]);
    ++broken;
    horizontal += std::abs(B.nx[k]);
    central += std::abs(x - cx) < 0.125 * D;
  }
  ASSERT_GT(broken, 0u);
  // The band |x - cx| < D/8 holds 31.5% of the disk's area, and bonds of random directions have
  // a mean |nx| of 2/pi = 0.64: spread evenly, the breaks would give those.
  EXPECT_GT(central, 0.45 * static_cast<double>(broken)) << central << " of " << broken;
  EXPECT_GT(horizontal / static_cast<double>(broken), 0.72) << "opened across the vertical";
}

TEST(Strength, BrazilianDiskIsCutWhole) {
  const CaseConfig c = parse_case(material("brazilian"), "bz.toml");
  const Particles p = build_packing(c.packing, c.rows());
  double D = 0;
  const Particles cut = cut_disk_specimen(p, D);
  const Bounds b = disk_bounds(p);
  const double cx = 0.5 * (b.xmin + b.xmax), cy = 0.5 * (b.ymin + b.ymax);
  EXPECT_DOUBLE_EQ(D, std::min(b.width(), b.height()));
  // Kept: exactly the disks lying wholly inside the circle, in their order.
  std::size_t next = 0;
  for (std::size_t k = 0; k < p.size(); ++k) {
    const bool inside = std::hypot(p.x[k] - cx, p.y[k] - cy) + p.radius[k] <= 0.5 * D;
    if (!inside) continue;
    ASSERT_LT(next, cut.size());
    EXPECT_EQ(cut.x[next], p.x[k]);
    EXPECT_EQ(cut.radius[next], p.radius[k]);
    ++next;
  }
  EXPECT_EQ(next, cut.size());
  EXPECT_GT(next, 100u);
}

TEST(Strength, BrazilianJawsAreCentredAndTouchTheRim) {
  const CaseConfig c = parse_case(material("brazilian", 1, "jaw_width = 10.0\n"), "bz.toml");
  const Particles p = build_packing(c.packing, c.rows());
  double D = 0;
  const Particles disk = cut_disk_specimen(p, D);
  const StrengthGeometry g = strength_geometry(c, disk);
  const auto jaws = strength_platens(c, g);
  ASSERT_EQ(jaws.size(), 2u);
  for (const SegmentWall& w : jaws) {
    EXPECT_DOUBLE_EQ(w.bx - w.ax, 10.0);
    EXPECT_DOUBLE_EQ(0.5 * (w.ax + w.bx), g.cx);
    // No disk inside the jaw, one touching it.
    double closest = INFINITY;
    for (std::size_t k = 0; k < disk.size(); ++k) {
      double qx, qy;
      nearest_on_segment(w.ax, w.ay, w.bx, w.by, disk.x[k], disk.y[k], qx, qy);
      closest = std::min(closest, std::hypot(disk.x[k] - qx, disk.y[k] - qy) - disk.radius[k]);
    }
    EXPECT_NEAR(closest, 0.0, 1e-9) << w.name;
  }
  EXPECT_THROW(strength_geometry(
                   parse_case(material("brazilian", 1, "jaw_width = 500.0\n"), "bz.toml"), disk),
               CaseError);
}

TEST(Strength, RefusesWhatItCannotRun) {
  auto message = [](const std::string& text, auto run) {
    try {
      run(parse_case(text, "bad.toml"));
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  const std::string unbreakable = test::rock_case(40, 80) + "[test]\ntype = \"ucs_failure\"\n";
  EXPECT_NE(message(unbreakable, [](const CaseConfig& c) { run_strength_case(c, {}); })
                .find("needs bonds that can break"),
            std::string::npos);
  EXPECT_NE(message(material("ucs_failure"), [](const CaseConfig& c) { run_static_case(c, ""); })
                .find("ucs_failure"),
            std::string::npos);
  for (const char* bad : {"post_peak = 1.0\n", "max_strain = 0.0\n", "platen_friction = -1.0\n"})
    EXPECT_NE(
        message(material("ucs_failure", 1, bad), [](const CaseConfig&) {})
            .find(std::string("test.") + std::string(bad).substr(0, std::string(bad).find(' '))),
        std::string::npos)
        << bad;
}
