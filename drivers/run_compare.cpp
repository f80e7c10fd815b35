#include "drivers/run_compare.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <sstream>

#include "drivers/Ucs3dTest.hpp"
#include "drivers/build_model.hpp"
#include "drivers/loading/LoadingTest.hpp"
#include "drivers/result_checks.hpp"
#include "drivers/run_case.hpp"
#include "drivers/run_punch.hpp"
#include "drivers/run_ucs3d.hpp"
#include "drivers/solver_pick.hpp"
#include "io/OutputSet.hpp"
#include "io/ResultWriter.hpp"
#include "io/Summary.hpp"
#include "reference/fem/FemProblem.hpp"
#include "reference/fem/Field.hpp"

namespace bdem {
namespace {

fem::ElementType element_type(const std::string& e) {
  return e == "q4" ? fem::ElementType::Q4 : e == "q8" ? fem::ElementType::Q8 : fem::ElementType::Q9;
}

struct FemRun {
  fem::Mesh mesh;
  fem::Solution solution;
  double punch_force = 0;
};

/// The FEM's mesh and displacements for result.xdmf, in the plane z = `z` (a 3D block's measured
/// layer). Its ux is the FEM's own: the two differ by summary.json's rigid_shift_x.
FemField fem_for_paraview(const FemRun& fe, double z) {
  FemField f;
  const fem::Mesh& mesh = fe.mesh;
  for (long node = 0; node < mesh.nodes(); ++node) {
    f.points.insert(f.points.end(), {mesh.x(node), mesh.y(node), z});
    f.displacement.insert(f.displacement.end(),
                          {fe.solution.u[2 * node], fe.solution.u[2 * node + 1], 0.0});
  }
  f.cells.assign(mesh.connectivity.begin(), mesh.connectivity.end());
  f.nodes_per_element = mesh.element_nodes();
  // Element.hpp's node order (corners counter-clockwise, then the mid-sides, then the centre) is
  // XDMF's (and VTK's) for these three.
  f.topology = mesh.type == fem::ElementType::Q4   ? "Quadrilateral"
               : mesh.type == fem::ElementType::Q8 ? "Quadrilateral_8"
                                                   : "Quadrilateral_9";
  return f;
}

// The case's boundary value problem on the specimen rectangle: rollers where the particle model
// has frictionless walls, the punch as a prescribed uy on the top nodes under it, and ux pinned
// at the bottom node nearest the particle model's pinned disk when no side wall holds x.
FemRun solve_fem(const CaseConfig& c, const Bounds& b, double h, const fem::Material& mat,
                 double xa, double xb, bool pin_x, double pin_x_at) {
  FemRun f;
  f.mesh = fem::make_rectangle_mesh(b.xmin, b.ymin, b.width(), b.height(), h,
                                    element_type(c.fem.element));
  fem::Constraints con;
  for (const auto& s : c.test.supports) {
    if (s == "bottom") con.rollers(f.mesh, fem::Side::Bottom);
    if (s == "left") con.rollers(f.mesh, fem::Side::Left);
    if (s == "right") con.rollers(f.mesh, fem::Side::Right);
  }
  con.punch(f.mesh, fem::Side::Top, xa, xb, -c.test.displacement);
  if (pin_x) con.fix(fem::nearest_node(f.mesh, pin_x_at, b.ymin), 0, 0.0);
  f.solution = fem::solve(f.mesh, mat, con, {}, {solver_type_without_model(c), c.solver.ordering});
  const auto under = fem::nodes_in_segment(f.mesh, fem::Side::Top, xa, xb);
  f.punch_force = -fem::total_reaction(f.solution, under, 1);
  return f;
}

// Signed distance of a particle centre from a measure line.
double line_offset(const Particles& p, std::size_t k, char axis, double value) {
  return axis == 'y' ? p.y[k] - value : p.x[k] - value;
}

double rel_l2(const std::vector<LineSample>& s, double LineSample::*a, double LineSample::*b) {
  double num = 0, den = 0;
  for (const auto& p : s) {
    num += (p.*a - p.*b) * (p.*a - p.*b);
    den += (p.*b) * (p.*b);
  }
  return den > 0 ? std::sqrt(num / den) : (num > 0 ? INFINITY : 0.0);
}

std::string number(double v) {
  std::ostringstream s;
  s.precision(8);
  s << v;
  return s.str();
}

} // namespace

Comparison run_compare(const CaseConfig& c, const std::string& out_dir) {
  test_for(c, Command::compare);
  const auto t0 = Clock::now();
  Comparison cmp;
  StaticSession session; // the UCS and the punch share the packing and the bonds
  const bool three_d = case_dimension(c) == 3;
  if (three_d) {
    refuse_punch_3d(c);
    // The DLSM block with uz = 0 is a plane-strain body: its in-plane readings are those of
    // nu / (1 - nu) and E / (1 - nu^2) (Eq. 31-32 inverted), so only the plane-strain FEM, given
    // the 3D constants, describes it.
    if (c.fem.plane != "strain")
      throw CaseError(c.file + ": fem.plane = \"" + c.fem.plane +
                      "\": a 3D model's punch is in plane strain (test.plane = \"strain\") and "
                      "compares with the plane-strain FEM only; set fem.plane = \"strain\"");
  }
  // 1. The constants, from the UCS of the same packing and bonds (a 3D block's in plane strain
  // too, like its punch: Eq. 31-32 below then give the 3D material's nu and E).
  CaseConfig ucs_case = c;
  ucs_case.test.type = "ucs";
  const bool fit = c.compare.constants == "fit";
  StaticRun ucs;
  if (three_d) {
    const nlohmann::json u = run_ucs3d_static(ucs_case, "");
    cmp.nu = u[fit ? "nu_fit" : "nu"].get<double>();
    cmp.E = u[fit ? "E_fit" : "E"].get<double>();
  } else {
    // The measure lines below read the whole specimen: every rank keeps it.
    ucs = run_static_case(ucs_case, "", &session, false);
    cmp.nu = fit ? ucs.measures.nu_fit : ucs.measures.nu;
    cmp.E = fit ? ucs.measures.E_fit : ucs.measures.E;
  }
  fem::Material mat;
  if (c.fem.plane == "strain") {
    mat.plane = fem::PlaneCondition::Strain;
    mat.nu = cmp.nu / (1 + cmp.nu);                                   // Eq. 31
    mat.E = cmp.E * (1 + 2 * cmp.nu) / ((1 + cmp.nu) * (1 + cmp.nu)); // Eq. 32
  } else {
    mat.nu = cmp.nu;
    mat.E = cmp.E;
  }
  cmp.fem_nu = mat.nu;
  cmp.fem_E = mat.E;
  // The measure lines, checked on the packing before the longer solves.
  // (A 3D block's are made and checked on the punch's model, below: its UCS keeps none.)
  const Particles& up = ucs.model.particles;
  const Bounds ub = three_d ? Bounds{} : disk_bounds(up);
  double ur = 0;
  for (double r : up.radius)
    ur += r / static_cast<double>(up.size());
  std::vector<std::string> specs = c.compare.lines;
  if (specs.empty() && !three_d)
    specs = {"y=" + number(ub.ymin + 0.5 * ub.height()),
             "x=" + number(ub.xmin + 0.25 * ub.width())};
  for (const auto& spec : three_d ? std::vector<std::string>{} : specs) {
    char axis = 0;
    double value = 0;
    parse_measure_line(spec, axis, value);
    bool hit = false;
    for (std::size_t k = 0; k < up.size() && !hit; ++k)
      hit = std::abs(line_offset(up, k, axis, value)) <= ur;
    if (!hit)
      throw CaseError(c.file + ": compare.lines: no particle centre lies within d/2 of '" + spec +
                      "' (the specimen spans x " + number(ub.xmin) + ".." + number(ub.xmax) +
                      ", y " + number(ub.ymin) + ".." + number(ub.ymax) + ")");
  }
  try {
    fem::validate(mat);
  } catch (const std::invalid_argument& e) {
    throw ModelError(std::string("the UCS gives constants the FEM cannot take: ") + e.what() +
                     (c.fem.plane == "stress" ? " (try fem.plane = \"strain\")" : ""));
  }

  // 2. The particle model's boundary value problem.
  // Its files are staged with the comparison's own at the end: all are committed together.
  PunchRun dem = run_punch_case(c, "", &session, false); // lines read it whole
  // Per unit thickness, as the FEM's: a 3D block's reaction over its depth.
  cmp.dem_punch_force =
      three_d ? dem.summary["punch_force_per_depth"].get<double>() : dem.measures.force;
  const Particles& p = dem.model.particles;
  const auto nc = static_cast<std::size_t>(dem.model.layout.components);
  const Bounds b = disk_bounds(p);
  double rmean = 0;
  for (double r : p.radius)
    rmean += r / static_cast<double>(p.size());
  const double d = 2 * rmean;
  // A lattice's rows: the coordinate of the row nearest `target` along p.*axis, ties to the lower.
  const auto nearest_row = [&](const std::vector<double>& axis, double target) {
    double best = axis[0];
    for (const double v : axis)
      if (std::abs(v - target) < std::abs(best - target) - 1e-9 * d ||
          (std::abs(std::abs(v - target) - std::abs(best - target)) <= 1e-9 * d && v < best))
        best = v;
    return best;
  };
  // A 3D block's default lines run along its rows of centres nearest H/2 and W/4 (the middle of
  // an even count of rows lies d/2 from two), and are read on its layer nearest mid-depth (the z
  // faces' layers, with fewer bonds, move a little differently).
  double layer_z = 0;
  if (three_d) {
    if (specs.empty())
      specs = {"y=" + number(nearest_row(p.y, b.ymin + 0.5 * b.height())),
               "x=" + number(nearest_row(p.x, b.xmin + 0.25 * b.width()))};
    layer_z = nearest_row(p.z, sphere_bounds(p).mid(2));
  }

  // 3. The FEM, on the chosen mesh and on one of half its element size (to say how converged
  // the reference is on the measure lines).
  const double h = c.fem.element_size.value_or(d);
  // The refinement check's mesh (h / 2) must fit: past 1e7 nodes (2e7 unknowns, an assembled
  // matrix and factor of tens of GB) it would not, whatever the machine.
  constexpr double most_nodes = 1e7;
  const double order = c.fem.element == "q4" ? 1 : 2;
  const double nodes =
      (order * std::ceil(2 * b.width() / h) + 1) * (order * std::ceil(2 * b.height() / h) + 1);
  if (!(nodes <= most_nodes)) {
    std::ostringstream s;
    s << c.file << ": fem.element_size = " << h << " m meshes the " << b.width() << " m x "
      << b.height() << " m specimen (at h/2, for the refinement check) with " << nodes
      << " nodes, more than " << most_nodes << "; at least "
      << std::sqrt(4 * order * order * b.width() * b.height() / most_nodes) << " m";
    throw CaseError(s.str());
  }
  const bool pin_x = dem.pinned_particle >= 0;
  const double pin_at = pin_x ? p.x[dem.pinned_particle] : 0;
  const FemRun fe = solve_fem(c, b, h, mat, dem.xa, dem.xb, pin_x, pin_at);
  const FemRun fine = solve_fem(c, b, h / 2, mat, dem.xa, dem.xb, pin_x, pin_at);
  cmp.fem_punch_force = fe.punch_force;

  // 4. Rigid x-translation between the two (each pins its own point): the mean difference over
  // every particle.
  if (pin_x) {
    double sum = 0;
    for (std::size_t k = 0; k < p.size(); ++k)
      sum += dem.result.u[nc * k] - fem::displacement_at(fe.mesh, fe.solution.u, p.x[k], p.y[k])[0];
    cmp.rigid_shift_x = sum / static_cast<double>(p.size());
  }

  // 5. Measure lines: the particles whose centres lie within d/2 of each.
  for (const auto& spec : specs) {
    MeasureLine line;
    line.name = spec;
    parse_measure_line(spec, line.axis, line.value);
    for (std::size_t k = 0; k < p.size(); ++k) {
      if (std::abs(line_offset(p, k, line.axis, line.value)) > 0.5 * d) continue;
      if (three_d && std::abs(p.z[k] - layer_z) > 0.25 * d) continue;
      LineSample s;
      s.x = p.x[k];
      s.y = p.y[k];
      s.s = line.axis == 'y' ? s.x : s.y;
      s.dem_ux = dem.result.u[nc * k] - cmp.rigid_shift_x;
      s.dem_uy = dem.result.u[nc * k + 1];
      const auto u = fem::displacement_at(fe.mesh, fe.solution.u, s.x, s.y);
      const auto uf = fem::displacement_at(fine.mesh, fine.solution.u, s.x, s.y);
      s.fem_ux = u[0], s.fem_uy = u[1], s.fem_fine_ux = uf[0], s.fem_fine_uy = uf[1];
      line.samples.push_back(s);
    }
    if (line.samples.empty())
      throw CaseError(c.file + ": compare.lines: no particle centre lies within d/2 of '" + spec +
                      "' (the specimen spans x " + number(b.xmin) + ".." + number(b.xmax) + ", y " +
                      number(b.ymin) + ".." + number(b.ymax) + ")");
    std::sort(line.samples.begin(), line.samples.end(),
              [](const LineSample& a, const LineSample& z) { return a.s < z.s; });
    line.rel_l2_ux = rel_l2(line.samples, &LineSample::dem_ux, &LineSample::fem_ux);
    line.rel_l2_uy = rel_l2(line.samples, &LineSample::dem_uy, &LineSample::fem_uy);
    line.refinement_ux = rel_l2(line.samples, &LineSample::fem_ux, &LineSample::fem_fine_ux);
    line.refinement_uy = rel_l2(line.samples, &LineSample::fem_uy, &LineSample::fem_fine_uy);
    cmp.lines.push_back(std::move(line));
  }

  // 6. The record.
  std::unique_ptr<OutputSet> set;
  if (!out_dir.empty()) {
    set = std::make_unique<OutputSet>(out_dir);
    const FemField fem_field = fem_for_paraview(fe, three_d ? layer_z : 0.0);
    stage_static_result(c, dem.model, dem.result, *set, dem.summary, &fem_field);
  }
  nlohmann::json j;
  j["case"] = c.name;
  j["file"] = c.file;
  j["constants"] = {{"nu_ucs", cmp.nu},
                    {"E_ucs", cmp.E},
                    {"plane", c.fem.plane},
                    {"fem_nu", mat.nu},
                    {"fem_E", mat.E},
                    {"from", std::string(fit ? "UCS, nu_fit and E_fit" : "UCS, Eq. 29-30") +
                                 std::string(three_d ? " of the 3D block in plane strain" : "") +
                                 std::string(c.fem.plane == "strain" ? " then Eq. 31-32" : "")}};
  if (three_d) j["dimension"] = 3;
  j["dem"] = dem.summary;
  j["fem"] = {{"element", c.fem.element},
              {"element_size", h},
              {"elements", {fe.mesh.nx, fe.mesh.ny}},
              {"nodes", fe.mesh.nodes()},
              {"residual", fe.solution.residual}};
  j["punch_force"] = {{"dem", cmp.dem_punch_force},
                      {"fem", cmp.fem_punch_force},
                      {"dem_over_fem", cmp.dem_punch_force / cmp.fem_punch_force}};
  j["rigid_shift_x"] = cmp.rigid_shift_x;
  j["lines"] = nlohmann::json::array();
  for (const auto& l : cmp.lines) {
    std::string file = l.name;
    for (char& ch : file)
      if (!std::isalnum(static_cast<unsigned char>(ch)) && ch != '.' && ch != '-') ch = '_';
    file += ".csv";
    j["lines"].push_back({{"line", l.name},
                          {"points", l.samples.size()},
                          {"rel_l2_ux", l.rel_l2_ux},
                          {"rel_l2_uy", l.rel_l2_uy},
                          {"fem_refinement_ux", l.refinement_ux},
                          {"fem_refinement_uy", l.refinement_uy},
                          {"csv", "lines/" + file}});
    if (!set) continue;
    std::ostringstream csv;
    csv.precision(12);
    csv << "s,x,y,dem_ux,dem_uy,fem_ux,fem_uy,fem_fine_ux,fem_fine_uy\n";
    for (const auto& s : l.samples)
      csv << s.s << ',' << s.x << ',' << s.y << ',' << s.dem_ux << ',' << s.dem_uy << ','
          << s.fem_ux << ',' << s.fem_uy << ',' << s.fem_fine_ux << ',' << s.fem_fine_uy << '\n';
    set->write_text("lines/" + file, csv.str());
  }
  j["seconds"] = since(t0);
  require_finite(j);
  if (set) {
    set->write_json("summary.json", j);
    set->commit();
  }
  cmp.summary = std::move(j);
  return cmp;
}

} // namespace bdem
