#include "io/ResultWriter.hpp"

#include <hdf5.h>
#include <unistd.h>

#include <cstddef>
#include <filesystem>
#include <locale>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

#include "io/Hdf5File.hpp"
#include "io/OutputSet.hpp"
#include "io/Summary.hpp"
#include "io/XdmfGrids.hpp"

namespace bdem {
namespace {

namespace fs = std::filesystem;

/// The datasets of a static result behind its grids.
xdmf::GridArrays static_arrays(const Model& model, std::size_t n, std::size_t m) {
  xdmf::GridArrays a;
  a.group = "/solution";
  a.particles = n;
  a.bonds = m;
  a.dim = model.layout.dim;
  a.geometry = "/particles/position";
  a.geometry_columns = model.particles.is_3d() ? 3 : 2;
  a.components = xdmf::component_names(model.layout);
  a.columns = model.layout.components;
  a.rotation = a.moment = has_rotation(model.layout);
  a.walls = wall_count(model);
  a.wall_corners = wall_corners(model);
  return a;
}

// --- HDF5 ----------------------------------------------------------------------------------------

void write_fem(hid_t file, const FemField& fem) {
  const hsize_t nodes = fem.points.size() / 3;
  const auto per = static_cast<hsize_t>(fem.nodes_per_element);
  hdf5::create_group(file, "/fem");
  hdf5::write_dataset(file, "/fem/points", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {nodes, 3},
                      fem.points.data());
  hdf5::write_dataset(file, "/fem/cells", H5T_STD_I64LE, H5T_NATIVE_INT64,
                      {fem.cells.size() / per, per}, fem.cells.data());
  hdf5::write_dataset(file, "/fem/displacement", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {nodes, 3},
                      fem.displacement.data());
}

void write_hdf5(const fs::path& path, const StaticOutput& out) {
  const hsize_t n = out.model->particles.size();
  const hsize_t m = out.model->bonds.size();
  const DofLayout& L = out.model->layout;
  const auto nc = static_cast<std::size_t>(L.components);

  hdf5::Handle file(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose,
                    "cannot create " + path.string());

  hdf5::create_group(file.get(), "/particles");
  hdf5::create_group(file.get(), "/bonds");
  hdf5::create_group(file.get(), "/solution");
  hdf5::write_model(file.get(), *out.model);

  hdf5::write_dataset(file.get(), "/solution/displacement", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE,
                      {n, nc}, out.displacement.data());
  hdf5::write_particle_arrays(file.get(), "/solution/", L, n, out.displacement, nullptr);
  std::vector<double> forces(3 * m);
  for (std::size_t k = 0; k < m; ++k) {
    forces[3 * k] = out.bond_forces[k].normal;
    forces[3 * k + 1] = out.bond_forces[k].shear;
    forces[3 * k + 2] = out.bond_forces[k].moment;
  }
  hdf5::write_dataset(file.get(), "/solution/bond_force", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {m, 3},
                      forces.data());
  hdf5::write_bond_arrays(file.get(), "/solution/", out.bond_forces, has_rotation(L));
  if (wall_count(*out.model) > 0)
    hdf5::write_wall_arrays(file.get(), "/solution/",
                            reference_walls(*out.model, particle_box(out.model->particles)));
  if (out.fem) write_fem(file.get(), *out.fem);

  // A file id stands for its root group, which is where the parameters live.
  hdf5::write_parameters(file.get(), out.numeric_parameters, out.text_parameters, "parameter");

  file.close("cannot close " + path.string());
}

// --- XDMF ----------------------------------------------------------------------------------------

/// Written against what ParaView's XDMF 3 reader (5.11) really does, which is narrower than the
/// XDMF 2 format it inherits: it skips HyperSlab and Function DataItems ("unrecognized array type")
/// and gives a Polyvertex without connectivity no cells at all. So every array is a direct
/// reference into result.h5 and the particles' connectivity 0..n-1 is written inline. Each of
/// particles, bonds, walls and the FEM is a Uniform grid of its own in the Domain: ParaView reads
/// them as the blocks of one data set; a reader of one grid (meshio) takes each alone.
std::string xdmf_text(const Model& model, std::size_t n, std::size_t m, const FemField* fem) {
  std::ostringstream x;
  x.imbue(std::locale::classic()); // no digit grouping in Dimensions
  x << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    << "<Xdmf Version=\"3.0\">\n"
    << "  <Domain>\n";
  const std::string indent = "    ";
  xdmf::GridArrays a = static_arrays(model, n, m);
  xdmf::write_particles_grid(x, indent, "particles", a);
  if (m > 0) xdmf::write_bonds_grid(x, indent, "bonds", a);
  if (a.walls > 0) xdmf::write_walls_grid(x, indent, "walls", a);
  if (fem)
    xdmf::write_fem_grid(x, indent, fem->points.size() / 3,
                         fem->cells.size() / static_cast<std::size_t>(fem->nodes_per_element),
                         fem->nodes_per_element, fem->topology);
  x << "  </Domain>\n"
    << "</Xdmf>\n";
  return x.str();
}

// --- checks --------------------------------------------------------------------------------------

/// Empty when `out` can be written; otherwise what is wrong with it.
std::string check(const StaticOutput& out) {
  if (out.model == nullptr) return "no model given";
  if (const std::string problem = validate_model(*out.model); !problem.empty()) return problem;
  const std::size_t n = out.model->particles.size();
  const std::size_t m = out.model->bonds.size();
  const auto nc = static_cast<std::size_t>(out.model->layout.components);
  if (out.displacement.size() != nc * n)
    return "displacement has " + std::to_string(out.displacement.size()) + " values, expected " +
           std::to_string(nc) + " per particle = " + std::to_string(nc * n);
  if (out.bond_forces.size() != m)
    return "bond_forces has " + std::to_string(out.bond_forces.size()) +
           " entries, expected one per bond = " + std::to_string(m);
  if (const FemField* f = out.fem) {
    const std::size_t nodes = f->points.size() / 3;
    if (f->points.size() % 3 != 0 || f->displacement.size() != f->points.size())
      return "the FEM field has " + std::to_string(f->points.size()) + " coordinates and " +
             std::to_string(f->displacement.size()) + " displacements, expected 3 per node of each";
    if (f->nodes_per_element <= 0 ||
        f->cells.size() % static_cast<std::size_t>(f->nodes_per_element) != 0)
      return "the FEM's cells are not " + std::to_string(f->nodes_per_element) + " nodes each";
    for (const std::int64_t id : f->cells)
      if (id < 0 || static_cast<std::size_t>(id) >= nodes)
        return "an FEM element names node " + std::to_string(id) + " of " + std::to_string(nodes);
  }
  return validate_parameters(out.numeric_parameters, out.text_parameters);
}

} // namespace

void commit_file(const std::string& tmp, const std::string& final_path) {
  std::error_code ec;
  fs::rename(tmp, final_path, ec);
  if (ec)
    throw std::runtime_error("cannot move " + tmp + " to " + final_path + ": " + ec.message());
}

namespace {
std::runtime_error failed(const fs::path& target, const std::string& what) {
  return std::runtime_error("cannot write " + target.string() + ": " + what);
}

void stage_xdmf(OutputSet& set, const std::string& prefix, const Model& model, std::size_t n,
                std::size_t m, const FemField* fem) {
  try {
    set.write_text(prefix + "result.xdmf", xdmf_text(model, n, m, fem));
  } catch (const std::exception& e) {
    throw failed(set.folder() / (prefix + "result.xdmf"), e.what());
  }
}

// Every rank writes its part into one temporary, named by rank 0's pid and staged in rank 0's set;
// rank 0 then adds the .xdmf, as a serial run does. A failure on any rank fails all.
void write_part_result(OutputSet& set, const StaticOutput& out, const std::string& prefix) {
  const fs::path folder = set.folder();
  const fs::path h5_final = folder / (prefix + "result.h5");
  const std::string problem = check(out);
  if (!all_ranks_ok(problem.empty()))
    throw failed(h5_final, problem.empty() ? "another rank's part cannot be written" : problem);
  std::error_code ec;
  fs::create_directories(h5_final.parent_path(), ec);
  if (!all_ranks_ok(fs::is_directory(h5_final.parent_path())))
    throw failed(h5_final, "cannot create output folder " + h5_final.parent_path().string());
  const long long pid = rank0_value(::getpid());
  std::string error;
  std::size_t bonds = 0;
  try {
    const fs::path tmp = set.writes() ? set.stage(prefix + "result.h5")
                                      : temp_name(h5_final.parent_path(), "result.h5", pid);
    const hdf5::QuietErrors quiet;
    bonds = write_part_hdf5(tmp, out);
  } catch (const std::exception& e) {
    error = e.what();
  }
  if (!all_ranks_ok(error.empty()))
    throw failed(h5_final, error.empty() ? "another rank failed to write its part" : error);
  if (set.writes())
    stage_xdmf(set, prefix, *out.model, static_cast<std::size_t>(out.model->part.particles), bonds,
               out.fem);
}
} // namespace

void write_static_result(OutputSet& set, const StaticOutput& out, const std::string& prefix) {
  // A distributed model is written by all its ranks together (whatever writes_files says).
  if (out.model && out.model->part.active()) return write_part_result(set, out, prefix);
  if (!set.writes()) return;
  const fs::path h5_final = set.folder() / (prefix + "result.h5");

  // Checked before anything touches the disk, so bad input cannot cost an earlier result.
  if (const std::string problem = check(out); !problem.empty()) throw failed(h5_final, problem);

  try {
    const fs::path tmp = set.stage(prefix + "result.h5");
    const hdf5::QuietErrors quiet;
    write_hdf5(tmp, out);
  } catch (const std::exception& e) {
    throw failed(h5_final, e.what());
  }
  stage_xdmf(set, prefix, *out.model, out.model->particles.size(), out.model->bonds.size(),
             out.fem);
}

void write_static_result(const std::string& dir, const StaticOutput& out) {
  if (!(out.model && out.model->part.active()) && !writes_files()) return;
  const fs::path folder = dir.empty() ? fs::path(".") : fs::path(dir);
  std::unique_ptr<OutputSet> set;
  try {
    set = std::make_unique<OutputSet>(folder);
  } catch (const std::exception& e) {
    throw failed(folder / "result.h5", e.what());
  }
  write_static_result(*set, out);
  try {
    set->commit();
  } catch (const std::exception& e) {
    throw failed(folder / "result.h5", e.what());
  }
}

} // namespace bdem
