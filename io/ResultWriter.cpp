#include "io/ResultWriter.hpp"

#include <hdf5.h>
#include <unistd.h>

#include <cstddef>
#include <filesystem>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

#include "io/Hdf5File.hpp"
#include "io/OutputSet.hpp"
#include "io/Summary.hpp"

namespace bdem {
namespace {

namespace fs = std::filesystem;

// --- HDF5 ----------------------------------------------------------------------------------------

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
  // Only for result.xdmf: an XDMF vector has three components, and the (ux, uy, 0) it needs cannot
  // be cut out of /solution/displacement by any DataItem that ParaView's XDMF 3 reader evaluates.
  std::vector<double> xyz(3 * n, 0.0);
  for (std::size_t k = 0; k < n; ++k)
    for (int a = 0; a < L.dim; ++a)
      xyz[3 * k + a] = out.displacement[nc * k + L.translation(a)];
  hdf5::write_dataset(file.get(), "/solution/displacement_xyz", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE,
                      {n, 3}, xyz.data());
  std::vector<double> forces(3 * m);
  for (std::size_t k = 0; k < m; ++k) {
    forces[3 * k] = out.bond_forces[k].normal;
    forces[3 * k + 1] = out.bond_forces[k].shear;
    forces[3 * k + 2] = out.bond_forces[k].moment;
  }
  hdf5::write_dataset(file.get(), "/solution/bond_force", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {m, 3},
                      forces.data());

  // A file id stands for its root group, which is where the parameters live.
  hdf5::write_parameters(file.get(), out.numeric_parameters, out.text_parameters, "parameter");

  file.close("cannot close " + path.string());
}

// --- XDMF ----------------------------------------------------------------------------------------

/// Written against what ParaView's XDMF 3 reader (5.11) really does, which is narrower than the
/// XDMF 2 format it inherits: it skips HyperSlab and Function DataItems ("unrecognized array type")
/// and gives a Polyvertex without connectivity no cells at all. So every array is a direct
/// reference into result.h5, the vector comes from /solution/displacement_xyz, and the connectivity
/// 0..n-1 is written inline. Heavy data is referenced by bare file name: readers resolve it against
/// the .xdmf's own folder, so a result folder can be moved or copied whole.
std::string xdmf_text(std::size_t n, const DofLayout& layout) {
  std::ostringstream x;
  x << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    << "<Xdmf Version=\"3.0\">\n"
    << "  <Domain>\n"
    << "    <Grid Name=\"particles\" GridType=\"Uniform\">\n";
  const std::string indent = "      ";
  xdmf::write_polyvertex_topology(x, indent, n);
  xdmf::write_particle_geometry(x, indent, n, layout.dim);
  xdmf::write_node_attribute(x, indent, "displacement", "Vector", n, "/solution/displacement_xyz");
  // Matrix, not Vector: theta is no z displacement, so this must not become the active vector.
  xdmf::write_node_attribute(x, indent, xdmf::component_names(layout), "Matrix", n,
                             "/solution/displacement", layout.components);
  x << "    </Grid>\n"
    << "  </Domain>\n"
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

void stage_xdmf(OutputSet& set, const std::string& prefix, std::size_t n, const DofLayout& layout) {
  try {
    set.write_text(prefix + "result.xdmf", xdmf_text(n, layout));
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
  try {
    const fs::path tmp = set.writes() ? set.stage(prefix + "result.h5")
                                      : temp_name(h5_final.parent_path(), "result.h5", pid);
    const hdf5::QuietErrors quiet;
    write_part_hdf5(tmp, out);
  } catch (const std::exception& e) {
    error = e.what();
  }
  if (!all_ranks_ok(error.empty()))
    throw failed(h5_final, error.empty() ? "another rank failed to write its part" : error);
  if (set.writes())
    stage_xdmf(set, prefix, static_cast<std::size_t>(out.model->part.particles), out.model->layout);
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
  stage_xdmf(set, prefix, out.model->particles.size(), out.model->layout);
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
