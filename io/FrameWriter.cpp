#include "io/FrameWriter.hpp"

#include <hdf5.h>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <locale>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

#include "io/Hdf5File.hpp"
#include "io/OutputSet.hpp"
#include "io/XdmfGrids.hpp"

namespace bdem {
namespace {

namespace fs = std::filesystem;

using hdf5::Handle;

// --- XDMF ----------------------------------------------------------------------------------------

/// Shortest text that reads back as the same double, so a frame's Time matches /frames/time.
std::string exact(double v) {
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

/// What frame f's grids reference, from the sizes and what the frame held.
struct FrameContents {
  bool broken = false, fragments = false;
};

/// The same constraints as ResultWriter's xdmf_text (ParaView 5.11's XDMF 3 reader evaluates only
/// direct HDF references, and makes Polyvertex cells only from explicit connectivity), applied to
/// Temporal collections, one each for the particles, the bonds and the walls (ParaView plays them
/// together as the blocks of one data set; meshio's TimeSeriesReader reads one collection). The
/// n connectivity integers are the bulk of the text, so only the particles' first frame spells
/// them out; the others pull that Topology element in by XInclude, which both of ParaView's XDMF
/// readers resolve (the XDMF 3 one also reuses the item it already built).
std::string xdmf_text(const Model& model, std::size_t n, std::size_t m,
                      const std::vector<double>& times,
                      const std::vector<FrameContents>& contents) {
  std::ostringstream x;
  // A locale with digit grouping would turn 1000 into "1,000" in Dimensions.
  x.imbue(std::locale::classic());
  x << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    << "<Xdmf Version=\"3.0\" xmlns:xi=\"http://www.w3.org/2001/XInclude\">\n"
    << "  <Domain>\n";
  const auto arrays = [&](std::size_t f) {
    xdmf::GridArrays a;
    a.group = "/frames/" + std::to_string(f);
    a.particles = n;
    a.bonds = m;
    a.walls = wall_count(model);
    a.wall_corners = wall_corners(model);
    a.dim = model.layout.dim;
    a.geometry = a.group + "/position";
    a.geometry_columns = 3;
    a.components = xdmf::component_names(model.layout);
    a.columns = model.layout.components;
    a.rotation = a.moment = has_rotation(model.layout);
    a.velocities = true;
    a.fragments = contents[f].fragments;
    a.broken = contents[f].broken;
    a.time = exact(times[f]);
    return a;
  };
  const auto collection = [&](const char* name, auto&& grid) {
    x << "    <Grid Name=\"" << name << "\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
    for (std::size_t f = 0; f < times.size(); ++f)
      grid(arrays(f), f);
    x << "    </Grid>\n";
  };
  const std::string indent = "      ";
  collection("particles", [&](xdmf::GridArrays a, std::size_t f) {
    a.include_topology = f > 0;
    xdmf::write_particles_grid(x, indent, "frame_" + std::to_string(f), a);
  });
  if (m > 0)
    collection("bonds", [&](const xdmf::GridArrays& a, std::size_t f) {
      xdmf::write_bonds_grid(x, indent, "frame_" + std::to_string(f), a);
    });
  if (wall_count(model) > 0)
    collection("walls", [&](const xdmf::GridArrays& a, std::size_t f) {
      xdmf::write_walls_grid(x, indent, "frame_" + std::to_string(f), a);
    });
  x << "  </Domain>\n"
    << "</Xdmf>\n";
  return x.str();
}

std::runtime_error failed(const fs::path& target, const std::string& what) {
  return std::runtime_error("cannot write " + target.string() + ": " + what);
}

} // namespace

struct FrameWriter::Impl {
  enum class State { open, finished, failed };

  fs::path h5_final, xdmf_final;
  std::size_t n = 0, m = 0; ///< the sizes /particles and /bonds were written with
  DofLayout layout;         ///< of the model: the columns of displacement and velocity
  const Model* model = nullptr;
  ParticleBox box; ///< of the reference places: the planar walls are drawn across it
  // Declared before `file`, so the file is closed before a set of its own removes its temporary.
  std::unique_ptr<OutputSet> own;
  OutputSet* set = nullptr;
  std::string prefix;
  fs::path h5_tmp;
  std::optional<Handle> file;
  std::vector<std::int64_t> steps;
  std::vector<double> times;
  std::vector<FrameContents> contents;
  std::vector<double> buffer; ///< reused by every frame for the arrays that need rearranging
  State state = State::open;

  Impl(std::unique_ptr<OutputSet> own_set, OutputSet* set, std::string prefix, const Model& model);
  void write_frame(long step, double time, const std::vector<double>& displacement,
                   const std::vector<double>& velocity, const std::vector<BondForce>& bond_forces,
                   const std::vector<BondBreak>* broken, const FrameScene* scene);
  void finish_hdf5(const std::map<std::string, double>& numeric,
                   const std::map<std::string, std::string>& text);

  /// Leaves nothing behind and refuses any further use: after a failed write the file's contents
  /// are unknown.
  void abandon() noexcept {
    const hdf5::QuietErrors quiet;
    state = State::failed;
    file.reset();
    own.reset();
  }
  void require_open() const {
    if (state == State::finished)
      throw std::logic_error("cannot write " + h5_final.string() + ": it is already finished");
    if (state == State::failed) throw failed(h5_final, "an earlier write to it failed");
  }
};

FrameWriter::Impl::Impl(std::unique_ptr<OutputSet> own_set, OutputSet* shared, std::string pre,
                        const Model& model)
    : own(std::move(own_set)), set(own ? own.get() : shared), prefix(std::move(pre)) {
  h5_final = set->folder() / (prefix + "result.h5");
  xdmf_final = set->folder() / (prefix + "result.xdmf");
  if (const std::string problem = validate_model(model); !problem.empty())
    throw failed(h5_final, problem);

  n = model.particles.size();
  m = model.bonds.size();
  layout = model.layout;
  this->model = &model;
  box = particle_box(model.particles);
  try {
    const hdf5::QuietErrors quiet;
    h5_tmp = set->stage(prefix + "result.h5");
    file.emplace(H5Fcreate(h5_tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose,
                 "cannot create " + h5_tmp.string());
    const hid_t f = file->get();
    hdf5::create_group(f, "/particles");
    hdf5::create_group(f, "/bonds");
    hdf5::create_group(f, "/frames");
    hdf5::write_model(f, model);
    if (H5Fflush(f, H5F_SCOPE_LOCAL) < 0) hdf5::fail("cannot flush " + h5_tmp.string());
  } catch (const std::exception& e) {
    abandon();
    throw failed(h5_final, e.what());
  }
}

void FrameWriter::Impl::write_frame(long step, double time, const std::vector<double>& displacement,
                                    const std::vector<double>& velocity,
                                    const std::vector<BondForce>& bond_forces,
                                    const std::vector<BondBreak>* broken, const FrameScene* scene) {
  const hid_t f = file->get();
  const std::string name = "/frames/" + std::to_string(steps.size());
  Handle group(H5Gcreate2(f, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose,
               "cannot create group " + name);
  const hid_t g = group.get();

  const auto nc = static_cast<std::size_t>(layout.components);
  hdf5::write_dataset(g, "displacement", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {n, nc},
                      displacement.data());
  hdf5::write_dataset(g, "velocity", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {n, nc}, velocity.data());
  // Only for result.xdmf: an XDMF vector has three components, and ParaView's XDMF 3 reader cannot
  // cut (ux, uy, 0) out of displacement with any DataItem it evaluates.
  hdf5::write_particle_arrays(g, "", layout, n, displacement, &velocity);
  // Where the particles are now: the geometry of this frame's grids.
  const Particles& p = model->particles;
  buffer.assign(3 * n, 0.0);
  for (std::size_t k = 0; k < n; ++k) {
    const double place[3] = {p.x[k], p.y[k], p.is_3d() ? p.z[k] : 0.0};
    for (int a = 0; a < 3; ++a) {
      const int t = a < layout.dim ? layout.translation(a) : -1;
      buffer[3 * k + static_cast<std::size_t>(a)] =
          place[a] + (t >= 0 ? displacement[nc * k + static_cast<std::size_t>(t)] : 0.0);
    }
  }
  hdf5::write_dataset(g, "position", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {n, 3}, buffer.data());
  hdf5::write_bond_arrays(g, "", bond_forces, has_rotation(layout));
  if (wall_count(*model) > 0)
    hdf5::write_wall_arrays(
        g, "",
        wall_shapes(*model, scene && scene->walls ? *scene->walls : model->walls, time, box));
  if (scene && scene->fragment) {
    const std::vector<std::int32_t> ids(scene->fragment->begin(), scene->fragment->end());
    hdf5::write_dataset(g, "fragment", H5T_STD_I32LE, H5T_NATIVE_INT32, {n}, ids.data());
  }
  buffer.resize(3 * m);
  for (std::size_t k = 0; k < m; ++k) {
    buffer[3 * k] = bond_forces[k].normal;
    buffer[3 * k + 1] = bond_forces[k].shear;
    buffer[3 * k + 2] = bond_forces[k].moment;
  }
  hdf5::write_dataset(g, "bond_force", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {m, 3}, buffer.data());
  if (broken) {
    std::vector<std::int8_t> flags(m);
    for (std::size_t k = 0; k < m; ++k)
      flags[k] = static_cast<std::int8_t>((*broken)[k]);
    hdf5::write_dataset(g, "bond_broken", H5T_STD_I8LE, H5T_NATIVE_INT8, {m}, flags.data());
  }

  const std::int64_t step64 = step;
  hdf5::write_scalar_attribute(g, "step", H5T_STD_I64LE, H5T_NATIVE_INT64, &step64, "attribute");
  hdf5::write_scalar_attribute(g, "time", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &time, "attribute");
  group.close("cannot close group " + name);
  // Out of HDF5's caches and into the file, so whoever watches the temporary sees the run advance
  // frame by frame instead of in bursts whenever a cache happens to fill.
  if (H5Fflush(f, H5F_SCOPE_LOCAL) < 0) hdf5::fail("cannot flush " + h5_tmp.string());

  steps.push_back(step64);
  times.push_back(time);
  contents.push_back({broken != nullptr, scene && scene->fragment});
}

void FrameWriter::Impl::finish_hdf5(const std::map<std::string, double>& numeric,
                                    const std::map<std::string, std::string>& text) {
  const hid_t f = file->get();
  const hsize_t count = steps.size();
  hdf5::write_dataset(f, "/frames/step", H5T_STD_I64LE, H5T_NATIVE_INT64, {count}, steps.data());
  hdf5::write_dataset(f, "/frames/time", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {count}, times.data());

  // A file id stands for its root group, which is where the parameters live.
  hdf5::write_parameters(f, numeric, text, "attribute");
  file->close("cannot close " + h5_tmp.string());
  file.reset();
}

namespace {
/// A set of its own in DIR, made once the model is known to be writable (a refused one leaves no
/// folder behind).
std::unique_ptr<OutputSet> own_folder(const std::string& dir, const Model& model) {
  const fs::path folder = dir.empty() ? fs::path(".") : fs::path(dir);
  if (const std::string problem = validate_model(model); !problem.empty())
    throw failed(folder / "result.h5", problem);
  try {
    return std::make_unique<OutputSet>(folder);
  } catch (const std::exception& e) {
    throw failed(folder / "result.h5", e.what());
  }
}
} // namespace

FrameWriter::FrameWriter(const std::string& dir, const Model& model)
    : impl_(std::make_unique<Impl>(own_folder(dir, model), nullptr, "", model)) {}

FrameWriter::FrameWriter(OutputSet& set, const std::string& prefix, const Model& model)
    : impl_(std::make_unique<Impl>(nullptr, &set, prefix, model)) {}

FrameWriter::~FrameWriter() {
  if (impl_->state != Impl::State::finished) impl_->abandon();
}

void FrameWriter::write_frame(long step, double time, const std::vector<double>& displacement,
                              const std::vector<double>& velocity,
                              const std::vector<BondForce>& bond_forces,
                              const std::vector<BondBreak>* broken, const FrameScene* scene) {
  Impl& w = *impl_;
  w.require_open();
  // Checked before anything is written, so a bad frame costs neither the file nor the writer.
  const std::string frame =
      "frame " + std::to_string(w.steps.size()) + " (step " + std::to_string(step) + "): ";
  const auto nc = static_cast<std::size_t>(w.layout.components);
  const std::string per = " per particle = " + std::to_string(nc * w.n);
  if (displacement.size() != nc * w.n)
    throw failed(w.h5_final, frame + "displacement has " + std::to_string(displacement.size()) +
                                 " values, expected " + std::to_string(nc) + per);
  if (velocity.size() != nc * w.n)
    throw failed(w.h5_final, frame + "velocity has " + std::to_string(velocity.size()) +
                                 " values, expected " + std::to_string(nc) + per);
  if (broken && broken->size() != w.m)
    throw failed(w.h5_final, frame + "broken has " + std::to_string(broken->size()) +
                                 " flags, expected one per bond = " + std::to_string(w.m));
  if (bond_forces.size() != w.m)
    throw failed(w.h5_final, frame + "bond_forces has " + std::to_string(bond_forces.size()) +
                                 " entries, expected one per bond = " + std::to_string(w.m));
  if (scene && scene->fragment && scene->fragment->size() != w.n)
    throw failed(w.h5_final, frame + "fragment has " + std::to_string(scene->fragment->size()) +
                                 " ids, expected one per particle = " + std::to_string(w.n));
  if (scene && scene->walls && scene->walls->size() != w.model->walls.size())
    throw failed(w.h5_final, frame + std::to_string(scene->walls->size()) +
                                 " walls, the model has " + std::to_string(w.model->walls.size()));
  // A NaN or infinite Time would make the XDMF collection unplayable.
  if (!std::isfinite(time))
    throw failed(w.h5_final, frame + "time is " + exact(time) + ", not a finite number");

  try {
    const hdf5::QuietErrors quiet;
    w.write_frame(step, time, displacement, velocity, bond_forces, broken, scene);
  } catch (const std::exception& e) {
    w.abandon();
    throw failed(w.h5_final, e.what());
  }
}

void FrameWriter::finish(const std::map<std::string, double>& numeric_parameters,
                         const std::map<std::string, std::string>& text_parameters) {
  Impl& w = *impl_;
  w.require_open();
  if (const std::string problem = validate_parameters(numeric_parameters, text_parameters);
      !problem.empty())
    throw failed(w.h5_final, problem);

  const auto attempt = [&w](const fs::path& target, const auto& step) {
    try {
      step();
    } catch (const std::exception& e) {
      w.abandon();
      throw failed(target, e.what());
    }
  };
  attempt(w.h5_final, [&] {
    const hdf5::QuietErrors quiet;
    w.finish_hdf5(numeric_parameters, text_parameters);
  });
  attempt(w.xdmf_final, [&] {
    w.set->write_text(w.prefix + "result.xdmf", xdmf_text(*w.model, w.n, w.m, w.times, w.contents));
  });
  if (w.own) attempt(w.h5_final, [&] { w.own->commit(); });
  w.state = Impl::State::finished;
}

long FrameWriter::frames() const {
  return static_cast<long>(impl_->steps.size());
}

} // namespace bdem
