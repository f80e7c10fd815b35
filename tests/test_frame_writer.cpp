// FrameWriter: every value of every frame read back with the HDF5 C API, the temporal XDMF, and
// the promise that nothing appears under the final names (nor is an earlier result touched) unless
// finish() succeeds.
#include <gtest/gtest.h>
#include <hdf5.h>
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <functional>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "io/FrameWriter.hpp"
#include "tests/builders.hpp"
#include "tests/hdf5_read.hpp"

using bdem::BondForce;
using bdem::Model;
using namespace h5read;
using bdem::test::tiny_model;
namespace fs = std::filesystem;

namespace {

/// Class and size of a dataset's file type, e.g. {H5T_FLOAT, 8}.
std::pair<H5T_class_t, std::size_t> type_of(hid_t file, const std::string& path) {
  H5 set(H5Dopen2(file, path.c_str(), H5P_DEFAULT), H5Dclose);
  H5 type(H5Dget_type(set.get()), H5Tclose);
  return {H5Tget_class(type.get()), H5Tget_size(type.get())};
}

/// A scalar attribute of `object` read as T, after checking its stored class and size.
template <class T>
T scalar_attr(hid_t object, const char* name, hid_t mem_type, H5T_class_t cls) {
  H5 attr(H5Aopen(object, name, H5P_DEFAULT), H5Aclose);
  if (!attr.ok()) {
    ADD_FAILURE() << "no attribute " << name;
    return T{};
  }
  H5 type(H5Aget_type(attr.get()), H5Tclose);
  EXPECT_EQ(H5Tget_class(type.get()), cls) << name;
  EXPECT_EQ(H5Tget_size(type.get()), sizeof(T)) << name;
  H5 space(H5Aget_space(attr.get()), H5Sclose);
  EXPECT_EQ(H5Sget_simple_extent_type(space.get()), H5S_SCALAR) << name;
  T v{};
  EXPECT_GE(H5Aread(attr.get(), mem_type, &v), 0) << name;
  return v;
}

std::size_t count_of(const std::string& text, const std::string& what) {
  std::size_t c = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1))
    ++c;
  return c;
}

const std::vector<std::string> kBothFiles{"result.h5", "result.xdmf"};

struct Frame {
  long step;
  double time;
  std::vector<double> displacement, velocity;
  std::vector<BondForce> forces;
};

/// Frame k of a made-up run of tiny_model(): every value distinct and not round in binary.
Frame tiny_frame(int k) {
  const double s = k + 1;
  Frame f;
  f.step = 250L * k + (k == 2 ? 3'000'000'000L : 0); // one step beyond 32 bits
  f.time = std::vector<double>{0.0, 1.0 / 3.0, 2.5e-4}[k];
  f.displacement = {1e-3 * s,  -2e-3 * s,   3e-4 * s, 4.5e-3 * s, -5.5e-3 * s,
                    -6e-4 * s, 7.25e-3 * s, 8e-3 * s, 0.1 * s};
  f.velocity = {0.1 / s,  -0.2 / s,  3.0 / s, 0.45 / s, -0.55 / s,
                -6.0 / s, 0.725 / s, 0.8 / s, 10 / s};
  f.forces = {{1.5e5 * s, -2.5e4 * s, 3.0e2 * s}, {-4.0e5 * s, 6.5e4 * s, -7.0e1 * s}};
  return f;
}

void write(bdem::FrameWriter& w, const Frame& f) {
  w.write_frame(f.step, f.time, f.displacement, f.velocity, f.forces);
}

const std::map<std::string, double> kNumeric{{"kn", 1e9}, {"ks_ratio", 0.25}, {"dwr", 1.0 / 3.0}};
const std::map<std::string, std::string> kText{{"case", "ucs_hex"}, {"note", "µ = 0.5"}};

/// The fixed model data, the frames and their step/time index, and the parameters.
void expect_file_holds(const fs::path& h5, const Model& m, const std::vector<Frame>& frames,
                       const std::map<std::string, double>& numeric,
                       const std::map<std::string, std::string>& text) {
  H5 file(H5Fopen(h5.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  ASSERT_TRUE(file.ok()) << h5;
  const hid_t f = file.get();
  const hsize_t n = m.particles.size();
  const hsize_t mb = m.bonds.size();

  EXPECT_EQ(dims_of(f, "/particles/position"), (std::vector<hsize_t>{n, 2}));
  EXPECT_EQ(dims_of(f, "/particles/radius"), (std::vector<hsize_t>{n}));
  EXPECT_EQ(dims_of(f, "/bonds/pairs"), (std::vector<hsize_t>{mb, 2}));
  EXPECT_EQ(type_of(f, "/bonds/pairs"), std::make_pair(H5T_INTEGER, std::size_t{8}));
  EXPECT_EQ(type_of(f, "/particles/position"), std::make_pair(H5T_FLOAT, std::size_t{8}));
  const auto pos = read_all<double>(f, "/particles/position", H5T_NATIVE_DOUBLE);
  ASSERT_EQ(pos.size(), 2 * n);
  for (std::size_t k = 0; k < n; ++k) {
    EXPECT_EQ(pos[2 * k], m.particles.x[k]);
    EXPECT_EQ(pos[2 * k + 1], m.particles.y[k]);
  }
  EXPECT_EQ(read_all<double>(f, "/particles/radius", H5T_NATIVE_DOUBLE), m.particles.radius);
  const auto pairs = read_all<std::int64_t>(f, "/bonds/pairs", H5T_NATIVE_INT64);
  ASSERT_EQ(pairs.size(), 2 * mb);
  for (std::size_t k = 0; k < mb; ++k) {
    EXPECT_EQ(pairs[2 * k], m.bonds.i[k]);
    EXPECT_EQ(pairs[2 * k + 1], m.bonds.j[k]);
  }

  std::vector<std::int64_t> steps;
  std::vector<double> times;
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const Frame& fr = frames[k];
    const std::string g = "/frames/" + std::to_string(k);
    SCOPED_TRACE(g);
    steps.push_back(fr.step);
    times.push_back(fr.time);
    for (const char* set : {"/displacement", "/displacement_xyz", "/velocity"}) {
      EXPECT_EQ(dims_of(f, g + set), (std::vector<hsize_t>{n, 3})) << set;
      EXPECT_EQ(type_of(f, g + set), std::make_pair(H5T_FLOAT, std::size_t{8})) << set;
    }
    EXPECT_EQ(dims_of(f, g + "/bond_force"), (std::vector<hsize_t>{mb, 3}));
    EXPECT_EQ(read_all<double>(f, g + "/displacement", H5T_NATIVE_DOUBLE), fr.displacement);
    EXPECT_EQ(read_all<double>(f, g + "/velocity", H5T_NATIVE_DOUBLE), fr.velocity);
    const auto xyz = read_all<double>(f, g + "/displacement_xyz", H5T_NATIVE_DOUBLE);
    ASSERT_EQ(xyz.size(), 3 * n);
    for (std::size_t p = 0; p < n; ++p) {
      EXPECT_EQ(xyz[3 * p], fr.displacement[3 * p]);
      EXPECT_EQ(xyz[3 * p + 1], fr.displacement[3 * p + 1]);
      EXPECT_EQ(xyz[3 * p + 2], 0.0);
    }
    const auto bf = read_all<double>(f, g + "/bond_force", H5T_NATIVE_DOUBLE);
    ASSERT_EQ(bf.size(), 3 * mb);
    for (std::size_t b = 0; b < mb; ++b) {
      EXPECT_EQ(bf[3 * b], fr.forces[b].normal);
      EXPECT_EQ(bf[3 * b + 1], fr.forces[b].shear);
      EXPECT_EQ(bf[3 * b + 2], fr.forces[b].moment);
    }
    // What result.xdmf shows: the places now, the vectors and the scalars apart.
    const auto position = read_all<double>(f, g + "/position", H5T_NATIVE_DOUBLE);
    const auto vxyz = read_all<double>(f, g + "/velocity_xyz", H5T_NATIVE_DOUBLE);
    const auto theta = read_all<double>(f, g + "/rotation", H5T_NATIVE_DOUBLE);
    const auto omega = read_all<double>(f, g + "/angular_velocity", H5T_NATIVE_DOUBLE);
    ASSERT_EQ(position.size(), 3 * n);
    ASSERT_EQ(vxyz.size(), 3 * n);
    ASSERT_EQ(theta.size(), n);
    ASSERT_EQ(omega.size(), n);
    for (std::size_t p = 0; p < n; ++p) {
      EXPECT_EQ(position[3 * p], m.particles.x[p] + fr.displacement[3 * p]);
      EXPECT_EQ(position[3 * p + 1], m.particles.y[p] + fr.displacement[3 * p + 1]);
      EXPECT_EQ(position[3 * p + 2], 0.0);
      EXPECT_EQ(vxyz[3 * p], fr.velocity[3 * p]);
      EXPECT_EQ(vxyz[3 * p + 1], fr.velocity[3 * p + 1]);
      EXPECT_EQ(vxyz[3 * p + 2], 0.0);
      EXPECT_EQ(theta[p], fr.displacement[3 * p + 2]);
      EXPECT_EQ(omega[p], fr.velocity[3 * p + 2]);
    }
    const auto normal = read_all<double>(f, g + "/bond_normal_force", H5T_NATIVE_DOUBLE);
    const auto shear = read_all<double>(f, g + "/bond_shear_force", H5T_NATIVE_DOUBLE);
    const auto moment = read_all<double>(f, g + "/bond_moment", H5T_NATIVE_DOUBLE);
    ASSERT_EQ(normal.size(), mb);
    ASSERT_EQ(shear.size(), mb);
    ASSERT_EQ(moment.size(), mb);
    for (std::size_t b = 0; b < mb; ++b) {
      EXPECT_EQ(normal[b], fr.forces[b].normal);
      EXPECT_EQ(shear[b], fr.forces[b].shear);
      EXPECT_EQ(moment[b], fr.forces[b].moment);
    }
    H5 group(H5Gopen2(f, g.c_str(), H5P_DEFAULT), H5Gclose);
    ASSERT_TRUE(group.ok());
    EXPECT_EQ(scalar_attr<std::int64_t>(group.get(), "step", H5T_NATIVE_INT64, H5T_INTEGER),
              fr.step);
    EXPECT_EQ(scalar_attr<double>(group.get(), "time", H5T_NATIVE_DOUBLE, H5T_FLOAT), fr.time);
  }
  // Nothing but the frames and their index under /frames.
  H5 frames_group(H5Gopen2(f, "/frames", H5P_DEFAULT), H5Gclose);
  ASSERT_TRUE(frames_group.ok());
  H5G_info_t info{};
  ASSERT_GE(H5Gget_info(frames_group.get(), &info), 0);
  EXPECT_EQ(info.nlinks, frames.size() + 2);

  EXPECT_EQ(dims_of(f, "/frames/step"), (std::vector<hsize_t>{frames.size()}));
  EXPECT_EQ(dims_of(f, "/frames/time"), (std::vector<hsize_t>{frames.size()}));
  EXPECT_EQ(type_of(f, "/frames/step"), std::make_pair(H5T_INTEGER, std::size_t{8}));
  EXPECT_EQ(type_of(f, "/frames/time"), std::make_pair(H5T_FLOAT, std::size_t{8}));
  EXPECT_EQ(read_all<std::int64_t>(f, "/frames/step", H5T_NATIVE_INT64), steps);
  EXPECT_EQ(read_all<double>(f, "/frames/time", H5T_NATIVE_DOUBLE), times);

  // Counted by iteration, which reads the same in HDF5 1.10 and 1.12+ (H5Oget_info differs).
  hsize_t at = 0;
  std::size_t root_attrs = 0;
  ASSERT_GE(H5Aiterate2(
                f, H5_INDEX_NAME, H5_ITER_INC, &at,
                [](hid_t, const char*, const H5A_info_t*, void* count) -> herr_t {
                  ++*static_cast<std::size_t*>(count);
                  return 0;
                },
                &root_attrs),
            0);
  EXPECT_EQ(root_attrs, numeric.size() + text.size());
  for (const auto& [name, value] : numeric)
    EXPECT_EQ(scalar_attr<double>(f, name.c_str(), H5T_NATIVE_DOUBLE, H5T_FLOAT), value) << name;
  for (const auto& [name, value] : text)
    EXPECT_EQ(string_attr(f, name.c_str()), value) << name;
}

/// Every element that opens also closes (or closes itself), and the document ends where it should.
void expect_balanced(const std::string& x) {
  for (const std::string tag :
       {"Xdmf", "Domain", "Grid", "Topology", "Geometry", "Attribute", "DataItem"}) {
    std::size_t open = count_of(x, "<" + tag + ">");
    for (auto at = x.find("<" + tag + " "); at != std::string::npos;
         at = x.find("<" + tag + " ", at + 1))
      if (x[x.find('>', at) - 1] != '/') ++open;
    EXPECT_EQ(open, count_of(x, "</" + tag + ">")) << tag;
  }
  EXPECT_EQ(x.rfind("</Xdmf>\n"), x.size() - 8);
}

std::string error_of(const std::function<void()>& action) {
  try {
    action();
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  ADD_FAILURE() << "no std::runtime_error";
  return "";
}

class FrameWriterTest : public ScratchFolderTest {
protected:
  FrameWriterTest() : ScratchFolderTest("bdem_frame_writer_") {}
  std::string tmp_h5() const { return ".result.h5.tmp-" + std::to_string(::getpid()); }
};

} // namespace

TEST_F(FrameWriterTest, ThreeFramesReadBackExactly) {
  const Model m = tiny_model();
  const fs::path dir = base_ / "not" / "yet" / "there";
  const std::vector<Frame> frames{tiny_frame(0), tiny_frame(1), tiny_frame(2)};

  testing::internal::CaptureStderr();
  {
    bdem::FrameWriter w(dir.string(), m);
    EXPECT_EQ(w.frames(), 0);
    for (const Frame& f : frames)
      write(w, f);
    EXPECT_EQ(w.frames(), 3);
    // Until finish() the data lives only under the temporary name.
    EXPECT_EQ(names_in(dir), std::vector<std::string>{tmp_h5()});
    w.finish(kNumeric, kText);
    EXPECT_EQ(w.frames(), 3);
  }
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");

  expect_file_holds(dir / "result.h5", m, frames, kNumeric, kText);
  EXPECT_EQ(names_in(dir), kBothFiles);

  const std::string x = slurp(dir / "result.xdmf");
  EXPECT_EQ(x.find("<?xml version=\"1.0\""), 0u);
  EXPECT_HAS(x, "<Xdmf Version=\"3.0\"");
  // One Temporal collection for the particles and one for the bonds (tiny_model has no walls).
  EXPECT_HAS(x, "<Grid Name=\"particles\" GridType=\"Collection\" CollectionType=\"Temporal\">");
  EXPECT_HAS(x, "<Grid Name=\"bonds\" GridType=\"Collection\" CollectionType=\"Temporal\">");
  EXPECT_EQ(count_of(x, "CollectionType=\"Temporal\""), 2u);
  EXPECT_EQ(count_of(x, "<Time Value="), 6u);
  EXPECT_EQ(count_of(x, "<Time Value=\"0\"/>"), 2u);
  EXPECT_EQ(count_of(x, "<Time Value=\"0.3333333333333333\"/>"), 2u); // every digit a double needs
  EXPECT_EQ(count_of(x, "<Time Value=\"0.00025\"/>"), 2u);
  EXPECT_EQ(count_of(x, "GridType=\"Uniform\""), 6u);
  EXPECT_HAS(x, "<Topology TopologyType=\"Polyvertex\" NumberOfElements=\"3\" "
                "NodesPerElement=\"1\">");
  // The particles' connectivity is spelled out once; their other frames include that Topology.
  EXPECT_EQ(count_of(x, "NodesPerElement=\"1\""), 1u);
  EXPECT_EQ(count_of(x, "Format=\"XML\""), 1u);
  EXPECT_EQ(count_of(x, "<xi:include xpointer=\"element(/1/1/1/1/2)\"/>"), 2u);
  // Every frame's particles and bonds on the places of that frame.
  EXPECT_EQ(count_of(x, "GeometryType=\"XYZ\""), 6u);
  EXPECT_EQ(count_of(x, ">result.h5:/particles/radius<"), 3u);
  // The bonds: pairs as 2-node lines, their forces as cell data.
  EXPECT_EQ(count_of(x, "<Topology TopologyType=\"Polyline\" NumberOfElements=\"2\" "
                        "NodesPerElement=\"2\">"),
            3u);
  EXPECT_EQ(count_of(x, "Dimensions=\"2 2\" NumberType=\"Int\" Precision=\"8\" "
                        "Format=\"HDF\">result.h5:/bonds/pairs</DataItem>"),
            3u);
  for (int k = 0; k < 3; ++k) {
    const std::string g = "result.h5:/frames/" + std::to_string(k);
    EXPECT_EQ(count_of(x, "Dimensions=\"3 3\" NumberType=\"Float\" Precision=\"8\" "
                          "Format=\"HDF\">" +
                              g + "/position</DataItem>"),
              2u);
    EXPECT_HAS(x, "Dimensions=\"3 3\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">" + g +
                      "/displacement_xyz</DataItem>");
    EXPECT_HAS(x, ">" + g + "/velocity_xyz<");
    EXPECT_HAS(x, ">" + g + "/displacement<");
    EXPECT_HAS(x, ">" + g + "/rotation<");
    EXPECT_HAS(x, ">" + g + "/angular_velocity<");
    for (const char* set : {"/bond_normal_force<", "/bond_shear_force<", "/bond_moment<"})
      EXPECT_HAS(x,
                 "Dimensions=\"2\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">" + g + set);
  }
  // No broken flags or fragments were given.
  EXPECT_EQ(x.find("broken"), std::string::npos);
  EXPECT_EQ(x.find("fragment"), std::string::npos);
  // Particles and bonds each have the displacement vector (Warp By Vector moves both).
  EXPECT_EQ(count_of(x, "<Attribute Name=\"displacement\" AttributeType=\"Vector\" "
                        "Center=\"Node\">"),
            6u);
  // The velocity a vector of m/s, omega apart.
  EXPECT_EQ(count_of(x, "<Attribute Name=\"velocity\" AttributeType=\"Vector\" Center=\"Node\">"),
            3u);
  EXPECT_EQ(count_of(x, "<Attribute Name=\"angular_velocity\" AttributeType=\"Scalar\" "
                        "Center=\"Node\">"),
            3u);
  for (const char* force : {"normal_force", "shear_force", "moment"})
    EXPECT_EQ(count_of(x, std::string("<Attribute Name=\"") + force +
                              "\" AttributeType=\"Scalar\" Center=\"Cell\">"),
              3u)
        << force;
  EXPECT_EQ(count_of(x, "<Attribute Name=\"ux_uy_theta\" AttributeType=\"Matrix\" "
                        "Center=\"Node\">"),
            3u);
  expect_balanced(x);
  // The folder must stay movable: no absolute path to the heavy data.
  EXPECT_EQ(x.find(base_.string()), std::string::npos) << x;
}

TEST_F(FrameWriterTest, DestroyedWithoutFinishLeavesNoFilesAndTheEarlierResult) {
  const Model m = tiny_model();
  const fs::path fresh = base_ / "fresh";
  {
    bdem::FrameWriter w(fresh.string(), m);
    write(w, tiny_frame(0));
  }
  EXPECT_TRUE(names_in(fresh).empty());

  {
    bdem::FrameWriter w(base_.string(), m);
    write(w, tiny_frame(0));
    w.finish(kNumeric, kText);
  }
  const std::string old_h5 = slurp(base_ / "result.h5");
  const std::string old_xdmf = slurp(base_ / "result.xdmf");
  ASSERT_FALSE(old_h5.empty());
  {
    bdem::FrameWriter w(base_.string(), m);
    write(w, tiny_frame(1));
    write(w, tiny_frame(2));
  }
  EXPECT_EQ(names_in(base_), (std::vector<std::string>{"fresh", "result.h5", "result.xdmf"}));
  EXPECT_TRUE(slurp(base_ / "result.h5") == old_h5);
  EXPECT_EQ(slurp(base_ / "result.xdmf"), old_xdmf);
}

TEST_F(FrameWriterTest, WrongSizeFrameIsRefusedAndTheWriterCanStillFinish) {
  const Model m = tiny_model();
  const std::string h5 = (base_ / "result.h5").string();
  bdem::FrameWriter w(base_.string(), m);
  write(w, tiny_frame(0));

  Frame bad = tiny_frame(1);
  bad.displacement.pop_back();
  std::string msg = error_of([&] { write(w, bad); });
  EXPECT_HAS(msg, "cannot write " + h5);
  EXPECT_HAS(msg, "frame 1 (step 250): displacement has 8 values, expected 3 per particle = 9");

  bad = tiny_frame(1);
  bad.velocity.push_back(0);
  msg = error_of([&] { write(w, bad); });
  EXPECT_HAS(msg, h5);
  EXPECT_HAS(msg, "velocity has 10 values, expected 3 per particle = 9");

  bad = tiny_frame(1);
  bad.forces.pop_back();
  msg = error_of([&] { write(w, bad); });
  EXPECT_HAS(msg, h5);
  EXPECT_HAS(msg, "bond_forces has 1 entries, expected one per bond = 2");

  bad = tiny_frame(1);
  bad.time = std::numeric_limits<double>::quiet_NaN();
  EXPECT_HAS(error_of([&] { write(w, bad); }), "not a finite number");

  EXPECT_EQ(w.frames(), 1);
  write(w, tiny_frame(1));
  w.finish(kNumeric, kText);
  EXPECT_EQ(w.frames(), 2);
  expect_file_holds(h5, m, {tiny_frame(0), tiny_frame(1)}, kNumeric, kText);
  EXPECT_EQ(names_in(base_), kBothFiles);
}

TEST_F(FrameWriterTest, ZeroFrames) {
  const Model m = tiny_model();
  {
    bdem::FrameWriter w(base_.string(), m);
    w.finish({}, {});
    EXPECT_EQ(w.frames(), 0);
  }
  expect_file_holds(base_ / "result.h5", m, {}, {}, {});
  EXPECT_EQ(names_in(base_), kBothFiles);
  const std::string x = slurp(base_ / "result.xdmf");
  EXPECT_HAS(x, "CollectionType=\"Temporal\">\n    </Grid>\n");
  EXPECT_EQ(count_of(x, "<Time"), 0u);
  expect_balanced(x);
}

TEST_F(FrameWriterTest, WriteFrameAfterFinishThrowsLogicError) {
  const Model m = tiny_model();
  bdem::FrameWriter w(base_.string(), m);
  write(w, tiny_frame(0));
  w.finish(kNumeric, kText);
  const Frame f = tiny_frame(1);
  EXPECT_THROW(write(w, f), std::logic_error);
  EXPECT_THROW(w.finish(kNumeric, kText), std::logic_error);
  EXPECT_EQ(w.frames(), 1);
  expect_file_holds(base_ / "result.h5", m, {tiny_frame(0)}, kNumeric, kText);
}

TEST_F(FrameWriterTest, BadParametersAreRefusedBeforeAnythingIsWritten) {
  const Model m = tiny_model();
  bdem::FrameWriter w(base_.string(), m);
  write(w, tiny_frame(0));
  std::map<std::string, std::string> text = kText;
  text["kn"] = "stiff";
  const std::string msg = error_of([&] { w.finish(kNumeric, text); });
  EXPECT_HAS(msg, (base_ / "result.h5").string());
  EXPECT_HAS(msg, "parameter 'kn' is given both as a number and as text");
  EXPECT_EQ(names_in(base_), std::vector<std::string>{tmp_h5()});
  write(w, tiny_frame(1));
  w.finish(kNumeric, kText);
  expect_file_holds(base_ / "result.h5", m, {tiny_frame(0), tiny_frame(1)}, kNumeric, kText);
}

TEST_F(FrameWriterTest, InconsistentModelIsRefusedAndLeavesNothing) {
  Model m = tiny_model();
  m.bonds.j[1] = 3;
  const fs::path dir = base_ / "out";
  const std::string msg = error_of([&] { bdem::FrameWriter w(dir.string(), m); });
  EXPECT_HAS(msg, (dir / "result.h5").string());
  EXPECT_HAS(msg, "bond 1 joins particles 1 and 3, but there are 3 particles");
  EXPECT_FALSE(fs::exists(dir));

  m = tiny_model();
  m.particles.radius.pop_back();
  EXPECT_HAS(error_of([&] { bdem::FrameWriter w(dir.string(), m); }),
             "particle arrays differ in length (x 3, y 3, radius 2)");
}

TEST_F(FrameWriterTest, HdfFailureIsReportedQuietlyAndNamesTheFile) {
  const Model m = tiny_model();
  // A non-empty folder where the temporary should go makes H5Fcreate itself fail.
  const fs::path blocker = base_ / tmp_h5();
  fs::create_directories(blocker / "keep");
  testing::internal::CaptureStderr();
  const std::string msg = error_of([&] { bdem::FrameWriter w(base_.string(), m); });
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
  EXPECT_HAS(msg, "cannot write " + (base_ / "result.h5").string());
  EXPECT_HAS(msg, "cannot create " + blocker.string());
  EXPECT_TRUE(fs::is_directory(blocker / "keep"));
}

TEST_F(FrameWriterTest, FailedRenameLeavesNoTemporaryAndRefusesMore) {
  const Model m = tiny_model();
  // A non-empty folder under the final name cannot be replaced by a file.
  fs::create_directories(base_ / "result.h5" / "occupied");
  bdem::FrameWriter w(base_.string(), m);
  write(w, tiny_frame(0));
  const std::string msg = error_of([&] { w.finish(kNumeric, kText); });
  EXPECT_HAS(msg, "cannot write " + (base_ / "result.h5").string());
  EXPECT_HAS(msg, "cannot move");
  EXPECT_EQ(names_in(base_), std::vector<std::string>{"result.h5"});
  EXPECT_HAS(error_of([&] { write(w, tiny_frame(1)); }), "an earlier write to it failed");
}

TEST_F(FrameWriterTest, ZeroParticles) {
  const Model m;
  {
    bdem::FrameWriter w(base_.string(), m);
    w.write_frame(0, 0.0, {}, {}, {});
    w.write_frame(10, 1e-3, {}, {}, {});
    w.finish({}, {});
  }
  expect_file_holds(base_ / "result.h5", m, {{0, 0.0, {}, {}, {}}, {10, 1e-3, {}, {}, {}}}, {}, {});
  const std::string x = slurp(base_ / "result.xdmf");
  EXPECT_HAS(x, "NumberOfElements=\"0\" NodesPerElement=\"1\"/>");
  expect_balanced(x);
}

// A planar wall moved by the solver and a segment wall moving at its velocity, drawn as lines
// where they are at each frame; the broken flags and fragment ids as the bonds' and particles'
// arrays.
TEST_F(FrameWriterTest, WallsBrokenFlagsAndFragmentsPerFrame) {
  Model m = tiny_model();
  m.walls = {bdem::Wall{"bottom", 0, 1, -0.8, 1e9, 0, 0}};
  m.segments = {bdem::SegmentWall{"cutter", 0, 2, 1, 3, 0.5, -1.0}};
  const Frame fr = tiny_frame(1); // time 1/3
  std::vector<bdem::Wall> moved = m.walls;
  moved[0].ux = 0.01, moved[0].uy = 0.02;
  const std::vector<bdem::BondBreak> broken{bdem::BondBreak::none, bdem::BondBreak::tension};
  const std::vector<int> fragment{0, 0, 1};
  bdem::FrameScene scene;
  scene.walls = &moved;
  scene.fragment = &fragment;
  {
    bdem::FrameWriter w(base_.string(), m);
    // A scene that does not fit the model is refused before anything is written.
    const std::vector<int> short_ids{0, 1};
    bdem::FrameScene bad = scene;
    bad.fragment = &short_ids;
    EXPECT_HAS(error_of([&] {
                 w.write_frame(fr.step, fr.time, fr.displacement, fr.velocity, fr.forces, &broken,
                               &bad);
               }),
               "fragment has 2 ids, expected one per particle = 3");
    w.write_frame(fr.step, fr.time, fr.displacement, fr.velocity, fr.forces, &broken, &scene);
    w.finish({}, {});
  }
  H5 file(H5Fopen((base_ / "result.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  ASSERT_TRUE(file.ok());
  // The particles span x -0.5 .. 2.625 (radii included): the bottom wall y = -0.8 across that,
  // moved by (0.01, 0.02); the cutter's ends moved by v t = (0.5, -1) / 3.
  const double t = 1.0 / 3.0;
  const std::vector<double> points{0.01 + 2.625, -0.8 + 0.02, 0, 0.01 - 0.5,  -0.8 + 0.02, 0,
                                   0.5 * t,      2 - t,       0, 1 + 0.5 * t, 3 - t,       0};
  const auto got = read_all<double>(file.get(), "/frames/0/wall_points", H5T_NATIVE_DOUBLE);
  ASSERT_EQ(got.size(), points.size());
  for (std::size_t k = 0; k < points.size(); ++k)
    EXPECT_DOUBLE_EQ(got[k], points[k]) << k;
  EXPECT_EQ(read_all<double>(file.get(), "/frames/0/wall_displacement", H5T_NATIVE_DOUBLE),
            (std::vector<double>{0.01, 0.02, 0, 0.01, 0.02, 0, 0.5 * t, -1.0 * t, 0, 0.5 * t,
                                 -1.0 * t, 0}));
  EXPECT_EQ(read_all<std::int32_t>(file.get(), "/frames/0/fragment", H5T_NATIVE_INT32),
            (std::vector<std::int32_t>{0, 0, 1}));
  EXPECT_EQ(read_all<std::int8_t>(file.get(), "/frames/0/bond_broken", H5T_NATIVE_INT8),
            (std::vector<std::int8_t>{0, 1}));
  const std::string x = slurp(base_ / "result.xdmf");
  EXPECT_HAS(x, "<Grid Name=\"walls\" GridType=\"Collection\" CollectionType=\"Temporal\">");
  EXPECT_HAS(x, "<Topology TopologyType=\"Polyline\" NumberOfElements=\"2\" "
                "NodesPerElement=\"2\">\n          <DataItem Dimensions=\"2 2\" NumberType=\"Int\" "
                "Precision=\"8\" Format=\"XML\">0 1 2 3</DataItem>");
  EXPECT_HAS(x, "Dimensions=\"4 3\" NumberType=\"Float\" Precision=\"8\" "
                "Format=\"HDF\">result.h5:/frames/0/wall_points</DataItem>");
  EXPECT_HAS(x, "<Attribute Name=\"broken\" AttributeType=\"Scalar\" Center=\"Cell\">\n"
                "          <DataItem Dimensions=\"2\" NumberType=\"Int\" Precision=\"1\" "
                "Format=\"HDF\">result.h5:/frames/0/bond_broken</DataItem>");
  EXPECT_HAS(x, "<Attribute Name=\"fragment\" AttributeType=\"Scalar\" Center=\"Node\">\n"
                "          <DataItem Dimensions=\"3\" NumberType=\"Int\" Precision=\"4\" "
                "Format=\"HDF\">result.h5:/frames/0/fragment</DataItem>");
  expect_balanced(x);
}
