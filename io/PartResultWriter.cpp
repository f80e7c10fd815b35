// result.h5 of a distributed solve, written by all ranks together into one file (parallel HDF5,
// MPI-IO). The file has the layout of a serial run's: particle rows in the whole model's ids, so
// scripts read both alike; the bonds come in rank order (each rank's bonds whose end i it owns),
// their pairs in whole-model ids.
#include <hdf5.h>
#include <mpi.h>

#include <algorithm>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "io/Hdf5File.hpp"
#include "io/ResultWriter.hpp"
#include "io/XdmfGrids.hpp"

namespace bdem {
namespace {

namespace fs = std::filesystem;

// Rank r writes the particle rows [first_row(r), first_row(r + 1)): contiguous slabs write fastest
// under MPI-IO, so each particle's values travel to the rank whose slab holds its id.
long long first_row(long long n, int r, int ranks) {
  return n * r / ranks;
}
int row_owner(long long id, long long n, int ranks) {
  int r = static_cast<int>(id * ranks / n);
  while (r + 1 < ranks && first_row(n, r + 1, ranks) <= id)
    ++r;
  while (r > 0 && first_row(n, r, ranks) > id)
    --r;
  return r;
}

// Rows [row0, row0 + rows) of a dataset of `total` rows and `cols` columns (cols 0: 1-D), by
// every rank collectively.
void write_rows(hid_t file, const std::string& path, hid_t file_type, hid_t mem_type, hsize_t total,
                hsize_t cols, hsize_t row0, hsize_t rows, const void* values, hid_t xfer) {
  const std::string what = "cannot write dataset " + path;
  const int rank = cols ? 2 : 1;
  const hsize_t dims[2] = {total, cols}, start[2] = {row0, 0}, count[2] = {rows, cols};
  hdf5::Handle space(H5Screate_simple(rank, dims, nullptr), H5Sclose, what);
  hdf5::Handle set(
      H5Dcreate2(file, path.c_str(), file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
      H5Dclose, what);
  hdf5::Handle mem(H5Screate_simple(rank, count, nullptr), H5Sclose, what);
  static const double nothing = 0; // a rank with no rows still takes part in the collective write
  if (rows == 0) {
    if (H5Sselect_none(space.get()) < 0 || H5Sselect_none(mem.get()) < 0) hdf5::fail(what);
    values = &nothing;
  } else if (H5Sselect_hyperslab(space.get(), H5S_SELECT_SET, start, nullptr, count, nullptr) < 0) {
    hdf5::fail(what);
  }
  if (H5Dwrite(set.get(), mem_type, mem.get(), space.get(), xfer, values) < 0) hdf5::fail(what);
}

} // namespace

bool all_ranks_ok(bool ok) {
  int v = ok ? 1 : 0;
  MPI_Allreduce(MPI_IN_PLACE, &v, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
  return v == 1;
}

long long rank0_value(long long value) {
  MPI_Bcast(&value, 1, MPI_LONG_LONG, 0, MPI_COMM_WORLD);
  return value;
}

bool is_rank0() {
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  return rank == 0;
}

std::size_t write_part_hdf5(const fs::path& path, const StaticOutput& out) {
  const Model& m = *out.model;
  if (out.fem) throw std::runtime_error("a distributed run writes no FEM field");
  const Partition& P = m.part;
  int rank = 0, ranks = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &ranks);
  const long long n = P.particles;

  // Each owned particle's record (id, x, y, r, then its layout's components: ux, uy, theta for
  // disks) to the rank writing its row.
  const DofLayout& L = m.layout;
  const int nc = L.components, rec = 4 + nc;
  std::vector<int> send(ranks, 0), recv(ranks, 0), sdis(ranks + 1, 0), rdis(ranks + 1, 0);
  for (std::size_t k = 0; k < P.owned; ++k)
    send[row_owner(P.global_id[k], n, ranks)] += rec;
  for (int r = 0; r < ranks; ++r)
    sdis[r + 1] = sdis[r] + send[r];
  std::vector<double> sbuf(sdis[ranks]);
  std::vector<int> fill(sdis.begin(), sdis.end() - 1);
  for (std::size_t k = 0; k < P.owned; ++k) {
    double* o = &sbuf[fill[row_owner(P.global_id[k], n, ranks)]];
    o[0] = static_cast<double>(P.global_id[k]);
    o[1] = m.particles.x[k], o[2] = m.particles.y[k], o[3] = m.particles.radius[k];
    std::copy_n(&out.displacement[static_cast<std::size_t>(nc) * k], nc, o + 4);
    fill[row_owner(P.global_id[k], n, ranks)] += rec;
  }
  MPI_Alltoall(send.data(), 1, MPI_INT, recv.data(), 1, MPI_INT, MPI_COMM_WORLD);
  for (int r = 0; r < ranks; ++r)
    rdis[r + 1] = rdis[r] + recv[r];
  std::vector<double> rbuf(rdis[ranks]);
  MPI_Alltoallv(sbuf.data(), send.data(), sdis.data(), MPI_DOUBLE, rbuf.data(), recv.data(),
                rdis.data(), MPI_DOUBLE, MPI_COMM_WORLD);
  sbuf = {};
  const long long row0 = first_row(n, rank, ranks), rows = first_row(n, rank + 1, ranks) - row0;
  if (static_cast<long long>(rbuf.size()) != rec * rows)
    throw std::runtime_error("the ranks' parts do not cover every particle once");
  std::vector<double> position(2 * rows), radius(rows), disp(nc * rows), xyz(3 * rows, 0.0);
  int rotation = -1; // the layout's rotation column (disks: theta)
  for (int c = 0; c < nc; ++c)
    if (L.is_rotation(c)) rotation = c;
  std::vector<double> theta(rotation >= 0 ? rows : 0);
  for (std::size_t q = 0; q < rbuf.size(); q += rec) {
    const long long k = static_cast<long long>(rbuf[q]) - row0;
    position[2 * k] = rbuf[q + 1], position[2 * k + 1] = rbuf[q + 2];
    radius[k] = rbuf[q + 3];
    for (int c = 0; c < nc; ++c)
      disp[nc * k + c] = rbuf[q + 4 + c];
    for (int a = 0; a < L.dim; ++a)
      xyz[3 * k + a] = rbuf[q + 4 + L.translation(a)];
    if (rotation >= 0) theta[k] = rbuf[q + 4 + rotation];
  }
  rbuf = {};

  // The bonds this rank writes: those whose end i it owns, after the lower ranks' ones.
  std::vector<std::int64_t> pairs;
  std::vector<double> force, normal, shear, moment;
  for (std::size_t b = 0; b < m.bonds.size(); ++b) {
    if (static_cast<std::size_t>(m.bonds.i[b]) >= P.owned) continue;
    pairs.push_back(P.global_id[m.bonds.i[b]]);
    pairs.push_back(P.global_id[m.bonds.j[b]]);
    force.push_back(out.bond_forces[b].normal);
    force.push_back(out.bond_forces[b].shear);
    force.push_back(out.bond_forces[b].moment);
    normal.push_back(out.bond_forces[b].normal);
    shear.push_back(out.bond_forces[b].shear);
    moment.push_back(out.bond_forces[b].moment);
  }
  long long mine = static_cast<long long>(pairs.size() / 2), b0 = 0, nb = 0;
  MPI_Exscan(&mine, &b0, 1, MPI_LONG_LONG, MPI_SUM, MPI_COMM_WORLD);
  if (rank == 0) b0 = 0;
  MPI_Allreduce(&mine, &nb, 1, MPI_LONG_LONG, MPI_SUM, MPI_COMM_WORLD);

  hdf5::Handle fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose, "cannot create file properties");
  if (H5Pset_fapl_mpio(fapl.get(), MPI_COMM_WORLD, MPI_INFO_NULL) < 0)
    hdf5::fail("cannot set MPI-IO on " + path.string());
  hdf5::Handle file(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.get()), H5Fclose,
                    "cannot create " + path.string());
  hdf5::Handle xfer(H5Pcreate(H5P_DATASET_XFER), H5Pclose, "cannot create transfer properties");
  if (H5Pset_dxpl_mpio(xfer.get(), H5FD_MPIO_COLLECTIVE) < 0)
    hdf5::fail("cannot set collective transfers");
  hdf5::create_group(file.get(), "/particles");
  hdf5::create_group(file.get(), "/bonds");
  hdf5::create_group(file.get(), "/solution");
  const auto N = static_cast<hsize_t>(n), R0 = static_cast<hsize_t>(row0),
             R = static_cast<hsize_t>(rows);
  const hid_t f64 = H5T_IEEE_F64LE, d = H5T_NATIVE_DOUBLE;
  write_rows(file.get(), "/particles/position", f64, d, N, 2, R0, R, position.data(), xfer.get());
  write_rows(file.get(), "/particles/radius", f64, d, N, 0, R0, R, radius.data(), xfer.get());
  write_rows(file.get(), "/bonds/pairs", H5T_STD_I64LE, H5T_NATIVE_INT64, static_cast<hsize_t>(nb),
             2, static_cast<hsize_t>(b0), static_cast<hsize_t>(mine), pairs.data(), xfer.get());
  write_rows(file.get(), "/solution/displacement", f64, d, N, static_cast<hsize_t>(nc), R0, R,
             disp.data(), xfer.get());
  write_rows(file.get(), "/solution/displacement_xyz", f64, d, N, 3, R0, R, xyz.data(), xfer.get());
  write_rows(file.get(), "/solution/bond_force", f64, d, static_cast<hsize_t>(nb), 3,
             static_cast<hsize_t>(b0), static_cast<hsize_t>(mine), force.data(), xfer.get());
  // The arrays result.xdmf shows, as a serial run writes them (io/GridDatasets.cpp).
  if (rotation >= 0)
    write_rows(file.get(), "/solution/rotation", f64, d, N, 0, R0, R, theta.data(), xfer.get());
  const auto NB = static_cast<hsize_t>(nb), B0 = static_cast<hsize_t>(b0),
             MINE = static_cast<hsize_t>(mine);
  write_rows(file.get(), "/solution/bond_normal_force", f64, d, NB, 0, B0, MINE, normal.data(),
             xfer.get());
  write_rows(file.get(), "/solution/bond_shear_force", f64, d, NB, 0, B0, MINE, shear.data(),
             xfer.get());
  if (rotation >= 0)
    write_rows(file.get(), "/solution/bond_moment", f64, d, NB, 0, B0, MINE, moment.data(),
               xfer.get());
  if (wall_count(m) > 0) {
    // Drawn across the whole model's box, as a serial run draws them; rank 0 writes the rows.
    ParticleBox box = particle_box(m.particles);
    if (m.particles.size() == 0) // a rank without particles widens nothing
      for (int a = 0; a < 3; ++a)
        box.lo[a] = 1e300, box.hi[a] = -1e300;
    MPI_Allreduce(MPI_IN_PLACE, box.lo, 3, MPI_DOUBLE, MPI_MIN, MPI_COMM_WORLD);
    MPI_Allreduce(MPI_IN_PLACE, box.hi, 3, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
    const WallShapes w = reference_walls(m, box);
    const auto points = static_cast<hsize_t>(w.points.size() / 3);
    const hsize_t mine_points = rank == 0 ? points : 0;
    write_rows(file.get(), "/solution/wall_points", f64, d, points, 3, 0, mine_points,
               w.points.data(), xfer.get());
    write_rows(file.get(), "/solution/wall_displacement", f64, d, points, 3, 0, mine_points,
               w.displacement.data(), xfer.get());
  }
  // Attributes are metadata: every rank writes the same ones.
  hdf5::write_parameters(file.get(), out.numeric_parameters, out.text_parameters, "parameter");
  file.close("cannot close " + path.string());
  return static_cast<std::size_t>(nb);
}

} // namespace bdem
