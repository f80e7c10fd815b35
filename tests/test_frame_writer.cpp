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
  EXPECT_HAS(x, "<Grid Name=\"frames\" GridType=\"Collection\" CollectionType=\"Temporal\">");
  EXPECT_EQ(count_of(x, "<Time Value="), 3u);
  EXPECT_HAS(x, "<Time Value=\"0\"/>");
  EXPECT_HAS(x, "<Time Value=\"0.3333333333333333\"/>"); // every digit a double needs
  EXPECT_HAS(x, "<Time Value=\"0.00025\"/>");
  EXPECT_EQ(count_of(x, "GridType=\"Uniform\""), 3u);
  EXPECT_HAS(x, "<Topology TopologyType=\"Polyvertex\" NumberOfElements=\"3\" "
                "NodesPerElement=\"1\">");
  // The connectivity is spelled out once; the other frames include that Topology.
  EXPECT_EQ(count_of(x, "NumberType=\"Int\""), 1u);
  EXPECT_EQ(count_of(x, "<xi:include xpointer=\"element(/1/1/1/1/2)\"/>"), 2u);
  EXPECT_EQ(count_of(x, "GeometryType=\"XY\""), 3u);
  EXPECT_EQ(count_of(x, "Dimensions=\"3 2\" NumberType=\"Float\" Precision=\"8\" "
                        "Format=\"HDF\">result.h5:/particles/position</DataItem>"),
            3u);
  EXPECT_EQ(count_of(x, ">result.h5:/particles/radius<"), 3u);
  for (int k = 0; k < 3; ++k) {
    const std::string g = "result.h5:/frames/" + std::to_string(k);
    EXPECT_HAS(x, "Dimensions=\"3 3\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">" + g +
                      "/displacement_xyz</DataItem>");
    EXPECT_HAS(x, ">" + g + "/velocity<");
    EXPECT_HAS(x, ">" + g + "/displacement<");
  }
  EXPECT_HAS(x, ">result.h5:/frames/2/displacement_xyz<");
  EXPECT_EQ(count_of(x, "<Attribute Name=\"displacement\" AttributeType=\"Vector\" "
                        "Center=\"Node\">"),
            3u);
  EXPECT_EQ(count_of(x, "<Attribute Name=\"velocity\" AttributeType=\"Matrix\" Center=\"Node\">"),
            3u);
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
