// result.h5 / result.xdmf: every value read back with the HDF5 C API, and failures that leave an
// earlier result exactly as it was.
#include <gtest/gtest.h>
#include <hdf5.h>
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "io/ResultWriter.hpp"
#include "tests/builders.hpp"
#include "tests/hdf5_read.hpp"

using namespace bdem;
using namespace h5read;
using bdem::test::tiny_model;
namespace fs = std::filesystem;

namespace {

H5T_class_t class_of(hid_t file, const char* path, std::size_t* size) {
  H5 set(H5Dopen2(file, path, H5P_DEFAULT), H5Dclose);
  H5 type(H5Dget_type(set.get()), H5Tclose);
  *size = H5Tget_size(type.get());
  return H5Tget_class(type.get());
}

double double_attr(hid_t file, const char* name) {
  H5 attr(H5Aopen(file, name, H5P_DEFAULT), H5Aclose);
  if (!attr.ok()) {
    ADD_FAILURE() << "no attribute " << name;
    return std::numeric_limits<double>::quiet_NaN();
  }
  double v = 0;
  EXPECT_GE(H5Aread(attr.get(), H5T_NATIVE_DOUBLE, &v), 0);
  return v;
}

StaticOutput tiny_output(const Model& m) {
  StaticOutput out;
  out.model = &m;
  out.displacement = {1e-3, -2e-3, 3e-4, 4.5e-3, -5.5e-3, -6e-4, 7.25e-3, 8e-3, 0.1};
  out.bond_forces = {{1.5e5, -2.5e4, 3.0e2}, {-4.0e5, 6.5e4, -7.0e1}};
  out.numeric_parameters = {{"kn", 1e9}, {"ks_ratio", 0.25}, {"dwr", 1.0 / 3.0}};
  out.text_parameters = {{"case", "ucs_hex"}, {"shear_lever", "mid_gap"}, {"note", "µ = 0.5"}};
  return out;
}

class ResultWriter : public ScratchFolderTest {
protected:
  ResultWriter() : ScratchFolderTest("bdem_result_writer_") {}
};

/// Everything write_static_result should have put into result.h5 for `out`.
void expect_file_holds(const fs::path& h5, const StaticOutput& out) {
  H5 file(H5Fopen(h5.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  ASSERT_TRUE(file.ok()) << h5;
  const Model& m = *out.model;
  const hsize_t n = m.particles.size();
  const hsize_t mb = m.bonds.size();

  EXPECT_EQ(dims_of(file.get(), "/particles/position"), (std::vector<hsize_t>{n, 2}));
  EXPECT_EQ(dims_of(file.get(), "/particles/radius"), (std::vector<hsize_t>{n}));
  EXPECT_EQ(dims_of(file.get(), "/bonds/pairs"), (std::vector<hsize_t>{mb, 2}));
  EXPECT_EQ(dims_of(file.get(), "/solution/displacement"), (std::vector<hsize_t>{n, 3}));
  EXPECT_EQ(dims_of(file.get(), "/solution/bond_force"), (std::vector<hsize_t>{mb, 3}));
  EXPECT_EQ(dims_of(file.get(), "/solution/displacement_xyz"), (std::vector<hsize_t>{n, 3}));

  std::size_t size = 0;
  EXPECT_EQ(class_of(file.get(), "/bonds/pairs", &size), H5T_INTEGER);
  EXPECT_EQ(size, 8u);
  EXPECT_EQ(class_of(file.get(), "/particles/position", &size), H5T_FLOAT);
  EXPECT_EQ(size, 8u);

  const auto pos = read_all<double>(file.get(), "/particles/position", H5T_NATIVE_DOUBLE);
  ASSERT_EQ(pos.size(), 2 * n);
  for (std::size_t k = 0; k < n; ++k) {
    EXPECT_EQ(pos[2 * k], m.particles.x[k]);
    EXPECT_EQ(pos[2 * k + 1], m.particles.y[k]);
  }
  EXPECT_EQ(read_all<double>(file.get(), "/particles/radius", H5T_NATIVE_DOUBLE),
            m.particles.radius);

  const auto pairs = read_all<std::int64_t>(file.get(), "/bonds/pairs", H5T_NATIVE_INT64);
  ASSERT_EQ(pairs.size(), 2 * mb);
  for (std::size_t k = 0; k < mb; ++k) {
    EXPECT_EQ(pairs[2 * k], m.bonds.i[k]);
    EXPECT_EQ(pairs[2 * k + 1], m.bonds.j[k]);
  }

  EXPECT_EQ(read_all<double>(file.get(), "/solution/displacement", H5T_NATIVE_DOUBLE),
            out.displacement);
  const auto xyz = read_all<double>(file.get(), "/solution/displacement_xyz", H5T_NATIVE_DOUBLE);
  ASSERT_EQ(xyz.size(), 3 * n);
  for (std::size_t k = 0; k < n; ++k) {
    EXPECT_EQ(xyz[3 * k], out.displacement[3 * k]);
    EXPECT_EQ(xyz[3 * k + 1], out.displacement[3 * k + 1]);
    EXPECT_EQ(xyz[3 * k + 2], 0.0);
  }
  const auto f = read_all<double>(file.get(), "/solution/bond_force", H5T_NATIVE_DOUBLE);
  ASSERT_EQ(f.size(), 3 * mb);
  for (std::size_t k = 0; k < mb; ++k) {
    EXPECT_EQ(f[3 * k], out.bond_forces[k].normal);
    EXPECT_EQ(f[3 * k + 1], out.bond_forces[k].shear);
    EXPECT_EQ(f[3 * k + 2], out.bond_forces[k].moment);
  }

  for (const auto& [name, value] : out.numeric_parameters)
    EXPECT_EQ(double_attr(file.get(), name.c_str()), value) << name;
  for (const auto& [name, value] : out.text_parameters)
    EXPECT_EQ(string_attr(file.get(), name.c_str()), value) << name;
}

} // namespace

TEST_F(ResultWriter, WritesEveryValueAndTheXdmfDescription) {
  const Model m = tiny_model();
  const StaticOutput out = tiny_output(m);
  const fs::path dir = base_ / "not" / "yet" / "there";

  testing::internal::CaptureStderr();
  write_static_result(dir.string(), out);
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");

  expect_file_holds(dir / "result.h5", out);
  // Nothing else: no temporary left behind.
  EXPECT_EQ(names_in(dir), (std::vector<std::string>{"result.h5", "result.xdmf"}));

  const std::string x = slurp(dir / "result.xdmf");
  EXPECT_EQ(x.find("<?xml version=\"1.0\""), 0u);
  EXPECT_HAS(x, "<Xdmf Version=\"3.0\">");
  EXPECT_HAS(x, "<Topology TopologyType=\"Polyvertex\" NumberOfElements=\"3\" "
                "NodesPerElement=\"1\">");
  // ParaView's XDMF 3 reader makes cells only from explicit connectivity.
  EXPECT_HAS(x, "<DataItem Dimensions=\"3\" NumberType=\"Int\" Precision=\"8\" "
                "Format=\"XML\">\n          0 1 2\n");
  EXPECT_HAS(x, "GeometryType=\"XY\"");
  EXPECT_HAS(x, "Dimensions=\"3 2\" NumberType=\"Float\" Precision=\"8\" "
                "Format=\"HDF\">result.h5:/particles/position</DataItem>");
  EXPECT_HAS(x, ">result.h5:/particles/radius<");
  EXPECT_HAS(x, "<Attribute Name=\"displacement\" AttributeType=\"Vector\" Center=\"Node\">");
  EXPECT_HAS(x, ">result.h5:/solution/displacement_xyz<");
  EXPECT_HAS(x, "<Attribute Name=\"ux_uy_theta\" AttributeType=\"Matrix\" Center=\"Node\">");
  EXPECT_HAS(x, ">result.h5:/solution/displacement<");
  // Well formed enough: every element that opens also closes, and the document ends.
  const auto count = [&x](const std::string& what) {
    std::size_t c = 0;
    for (auto at = x.find(what); at != std::string::npos; at = x.find(what, at + 1))
      ++c;
    return c;
  };
  for (const char* tag :
       {"Xdmf", "Domain", "Grid", "Topology", "Geometry", "Attribute", "DataItem"})
    EXPECT_EQ(count(std::string("<") + tag + " ") + count(std::string("<") + tag + ">"),
              count(std::string("</") + tag + ">"))
        << tag;
  EXPECT_EQ(x.rfind("</Xdmf>\n"), x.size() - 8);
  // The folder must stay movable: no absolute path to the heavy data.
  EXPECT_EQ(x.find(base_.string()), std::string::npos) << x;
}

TEST_F(ResultWriter, APointLatticeWritesItsTwoComponents) {
  // bonds.law = "central": the model's layout has ux, uy only; the displacement dataset and the
  // XDMF attribute follow it, the ParaView vector is (ux, uy, 0) as for disks.
  Model m = tiny_model();
  m.layout = DofLayout::point2d();
  StaticOutput out = tiny_output(m);
  out.displacement = {1e-3, -2e-3, 4.5e-3, -5.5e-3, 7.25e-3, 8e-3};
  write_static_result(base_.string(), out);
  H5 file(H5Fopen((base_ / "result.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  ASSERT_TRUE(file.ok());
  EXPECT_EQ(dims_of(file.get(), "/solution/displacement"), (std::vector<hsize_t>{3, 2}));
  EXPECT_EQ(read_all<double>(file.get(), "/solution/displacement", H5T_NATIVE_DOUBLE),
            out.displacement);
  EXPECT_EQ(read_all<double>(file.get(), "/solution/displacement_xyz", H5T_NATIVE_DOUBLE),
            (std::vector<double>{1e-3, -2e-3, 0, 4.5e-3, -5.5e-3, 0, 7.25e-3, 8e-3, 0}));
  const std::string x = slurp(base_ / "result.xdmf");
  EXPECT_HAS(x, "<Attribute Name=\"ux_uy\" AttributeType=\"Matrix\" Center=\"Node\">");
  EXPECT_HAS(x, "Dimensions=\"3 2\" NumberType=\"Float\" Precision=\"8\" "
                "Format=\"HDF\">result.h5:/solution/displacement<");
  // Three values a particle are a disk's, not this model's.
  out.displacement = tiny_output(tiny_model()).displacement;
  EXPECT_THROW(write_static_result((base_ / "again").string(), out), std::runtime_error);
}
TEST_F(ResultWriter, RewritingReplacesTheOldResult) {
  const Model m = tiny_model();
  StaticOutput out = tiny_output(m);
  write_static_result(base_.string(), out);
  out.displacement[4] = -42.0;
  out.numeric_parameters["kn"] = 2e9;
  write_static_result(base_.string(), out);
  expect_file_holds(base_ / "result.h5", out);
  EXPECT_EQ(names_in(base_), (std::vector<std::string>{"result.h5", "result.xdmf"}));
}

TEST_F(ResultWriter, InconsistentOutputIsRefusedAndTheOldResultSurvives) {
  const Model m = tiny_model();
  const StaticOutput good = tiny_output(m);
  write_static_result(base_.string(), good);
  const std::string old_xdmf = slurp(base_ / "result.xdmf");

  const auto error_of = [&](const StaticOutput& bad) -> std::string {
    try {
      write_static_result(base_.string(), bad);
    } catch (const std::runtime_error& e) {
      return e.what();
    }
    ADD_FAILURE() << "no exception";
    return "";
  };

  StaticOutput bad = good;
  bad.displacement.pop_back();
  std::string msg = error_of(bad);
  EXPECT_HAS(msg, (base_ / "result.h5").string());
  EXPECT_HAS(msg, "displacement has 8 values, expected 3 per particle = 9");

  bad = good;
  bad.bond_forces.push_back({1, 2, 3});
  EXPECT_HAS(error_of(bad), "bond_forces has 3 entries, expected one per bond = 2");

  bad = good;
  bad.model = nullptr;
  EXPECT_HAS(error_of(bad), "no model given");

  Model broken = tiny_model();
  broken.bonds.j[1] = 3;
  bad = good;
  bad.model = &broken;
  EXPECT_HAS(error_of(bad), "bond 1 joins particles 1 and 3, but there are 3 particles");

  bad = good;
  bad.text_parameters["kn"] = "stiff";
  EXPECT_HAS(error_of(bad), "parameter 'kn' is given both as a number and as text");

  expect_file_holds(base_ / "result.h5", good);
  EXPECT_EQ(slurp(base_ / "result.xdmf"), old_xdmf);
  EXPECT_EQ(names_in(base_), (std::vector<std::string>{"result.h5", "result.xdmf"}));
}

TEST_F(ResultWriter, HdfFailureIsReportedQuietlyAndTheOldResultSurvives) {
  const Model m = tiny_model();
  const StaticOutput good = tiny_output(m);
  write_static_result(base_.string(), good);

  // A folder where the temporary file should go makes H5Fcreate itself fail.
  const fs::path blocker = base_ / (".result.h5.tmp-" + std::to_string(::getpid()));
  fs::create_directory(blocker);
  fs::create_directory(blocker / "keep");
  StaticOutput other = good;
  other.displacement[0] = 99;

  testing::internal::CaptureStderr();
  std::string msg;
  try {
    write_static_result(base_.string(), other);
  } catch (const std::runtime_error& e) {
    msg = e.what();
  }
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
  EXPECT_HAS(msg, "cannot write " + (base_ / "result.h5").string());
  EXPECT_HAS(msg, "cannot create " + blocker.string());
  expect_file_holds(base_ / "result.h5", good);

  fs::remove_all(blocker);
  write_static_result(base_.string(), other);
  expect_file_holds(base_ / "result.h5", other);
}

TEST_F(ResultWriter, FailedRenameLeavesNoTemporary) {
  const Model m = tiny_model();
  // A non-empty folder under the final name cannot be replaced by a file.
  fs::create_directories(base_ / "result.h5" / "occupied");
  std::string msg;
  try {
    write_static_result(base_.string(), tiny_output(m));
  } catch (const std::runtime_error& e) {
    msg = e.what();
  }
  EXPECT_HAS(msg, "cannot write " + (base_ / "result.h5").string());
  EXPECT_HAS(msg, "cannot move");
  EXPECT_EQ(names_in(base_), (std::vector<std::string>{"result.h5"}));
  EXPECT_TRUE(fs::is_directory(base_ / "result.h5" / "occupied"));
}

TEST_F(ResultWriter, FolderThatCannotBeCreatedIsNamed) {
  std::ofstream(base_ / "plain_file") << "not a folder";
  const fs::path dir = base_ / "plain_file" / "results";
  const Model m = tiny_model();
  std::string msg;
  try {
    write_static_result(dir.string(), tiny_output(m));
  } catch (const std::runtime_error& e) {
    msg = e.what();
  }
  EXPECT_HAS(msg, "cannot create output folder " + dir.string());
  EXPECT_HAS(msg, (dir / "result.h5").string());
}

TEST_F(ResultWriter, ZeroBonds) {
  Model m = tiny_model();
  m.bonds = Bonds{};
  StaticOutput out = tiny_output(m);
  out.bond_forces.clear();
  write_static_result(base_.string(), out);
  expect_file_holds(base_ / "result.h5", out);
  EXPECT_HAS(slurp(base_ / "result.xdmf"), "NumberOfElements=\"3\"");
}

TEST_F(ResultWriter, ZeroParticlesAndNoParameters) {
  const Model m;
  StaticOutput out;
  out.model = &m;
  write_static_result(base_.string(), out);
  expect_file_holds(base_ / "result.h5", out);
  EXPECT_HAS(
      slurp(base_ / "result.xdmf"),
      "<Topology TopologyType=\"Polyvertex\" NumberOfElements=\"0\" NodesPerElement=\"1\"/>");
  EXPECT_EQ(names_in(base_), (std::vector<std::string>{"result.h5", "result.xdmf"}));
}

TEST(CommitFile, NamesBothFilesOnFailure) {
  const fs::path missing = fs::temp_directory_path() / "bdem_no_such_file_for_commit";
  try {
    commit_file(missing.string(), missing.string() + ".final");
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    const std::string msg = e.what();
    EXPECT_HAS(msg, missing.string());
    EXPECT_HAS(msg, missing.string() + ".final");
  }
}

// The bonds' forces as named arrays, the walls at their reference places with their prescribed
// displacement, and an FEM field as a grid of its own.
TEST_F(ResultWriter, BondArraysWallsAndTheFemField) {
  Model m = tiny_model();
  m.walls = {Wall{"top", 0, -1, -0.75, 1e9, 0, -1e-3}};
  StaticOutput out = tiny_output(m);
  FemField fem;
  fem.points = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
  fem.cells = {0, 1, 2, 3};
  fem.displacement = {0, 0, 0, 1e-4, 0, 0, 1e-4, -2e-4, 0, 0, -2e-4, 0};
  out.fem = &fem;
  write_static_result(base_.string(), out);
  expect_file_holds(base_ / "result.h5", out);
  H5 file(H5Fopen((base_ / "result.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  ASSERT_TRUE(file.ok());
  const auto column = [&](auto member) {
    std::vector<double> v;
    for (const BondForce& f : out.bond_forces)
      v.push_back(f.*member);
    return v;
  };
  EXPECT_EQ(read_all<double>(file.get(), "/solution/bond_normal_force", H5T_NATIVE_DOUBLE),
            column(&BondForce::normal));
  EXPECT_EQ(read_all<double>(file.get(), "/solution/bond_shear_force", H5T_NATIVE_DOUBLE),
            column(&BondForce::shear));
  EXPECT_EQ(read_all<double>(file.get(), "/solution/bond_moment", H5T_NATIVE_DOUBLE),
            column(&BondForce::moment));
  EXPECT_EQ(read_all<double>(file.get(), "/solution/rotation", H5T_NATIVE_DOUBLE),
            (std::vector<double>{out.displacement[2], out.displacement[5], out.displacement[8]}));
  // The plane y = 0.75 across the particles' x range -0.5 .. 2.625, not yet moved.
  const auto walls = read_all<double>(file.get(), "/solution/wall_points", H5T_NATIVE_DOUBLE);
  const std::vector<double> expected{-0.5, 0.75, 0, 2.625, 0.75, 0};
  ASSERT_EQ(walls.size(), expected.size());
  for (std::size_t k = 0; k < walls.size(); ++k)
    EXPECT_DOUBLE_EQ(walls[k], expected[k]) << k;
  EXPECT_EQ(read_all<double>(file.get(), "/solution/wall_displacement", H5T_NATIVE_DOUBLE),
            (std::vector<double>{0, -1e-3, 0, 0, -1e-3, 0}));
  EXPECT_EQ(read_all<double>(file.get(), "/fem/points", H5T_NATIVE_DOUBLE), fem.points);
  EXPECT_EQ(read_all<std::int64_t>(file.get(), "/fem/cells", H5T_NATIVE_INT64), fem.cells);
  EXPECT_EQ(read_all<double>(file.get(), "/fem/displacement", H5T_NATIVE_DOUBLE), fem.displacement);

  const std::string x = slurp(base_ / "result.xdmf");
  for (const char* grid : {"particles", "bonds", "walls", "fem"})
    EXPECT_HAS(x, std::string("<Grid Name=\"") + grid + "\" GridType=\"Uniform\">");
  EXPECT_HAS(x,
             "<Topology TopologyType=\"Polyline\" NumberOfElements=\"2\" NodesPerElement=\"2\">");
  EXPECT_HAS(x, "<Topology TopologyType=\"Quadrilateral\" NumberOfElements=\"1\" "
                "NodesPerElement=\"4\">");
  EXPECT_HAS(x, ">result.h5:/fem/cells<");
  for (const char* a : {"normal_force", "shear_force", "moment"})
    EXPECT_HAS(x, std::string("<Attribute Name=\"") + a +
                      "\" AttributeType=\"Scalar\" Center=\"Cell\">");
  EXPECT_EQ(x.find("broken"), std::string::npos); // a static solve breaks nothing

  // An element naming a node the field does not have is refused, the result above kept.
  fem.cells[3] = 4;
  EXPECT_THROW(write_static_result(base_.string(), out), std::runtime_error);
  EXPECT_EQ(slurp(base_ / "result.xdmf"), x);
}
