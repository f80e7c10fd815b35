// Packings read from CSV and from result.h5: exact values, and for every kind of bad file a
// message that names the file, the line and what is wrong.
#include <gtest/gtest.h>
#include <hdf5.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "io/FilePacking.hpp"
#include "io/Hdf5File.hpp"
#include "io/ResultWriter.hpp"
#include "tests/ThreadRanks.hpp"
#include "tests/builders.hpp"
#include "tests/hdf5_read.hpp"

using namespace bdem;
using namespace h5read;
using bdem::test::tiny_model;
namespace fs = std::filesystem;

namespace {

class FilePacking : public ScratchFolderTest {
protected:
  FilePacking() : ScratchFolderTest("bdem_file_packing_") {}

  std::string write(const std::string& name, const std::string& text) {
    const fs::path p = base_ / name;
    std::ofstream f(p, std::ios::binary);
    f << text;
    return p.string();
  }

  /// The message of the PackingFileError that reading `path` must throw.
  static std::string error_of(const std::string& path, double density = 2600) {
    try {
      read_packing_file(path, density);
    } catch (const PackingFileError& e) {
      return e.what();
    }
    ADD_FAILURE() << path << " was read without error";
    return {};
  }

  std::string csv_error(const std::string& text) { return error_of(write("bad.csv", text)); }

  /// A file with /particles/position and /particles/radius of the given shapes and values.
  std::string write_h5(const std::string& name, const std::vector<hsize_t>& pos_dims,
                       const std::vector<double>& pos, const std::vector<hsize_t>& rad_dims,
                       const std::vector<double>& rad) {
    const fs::path p = base_ / name;
    H5 file(H5Fcreate(p.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose);
    EXPECT_TRUE(file.ok());
    hdf5::create_group(file.get(), "/particles");
    hdf5::write_dataset(file.get(), "/particles/position", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE,
                        pos_dims, pos.data());
    hdf5::write_dataset(file.get(), "/particles/radius", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE,
                        rad_dims, rad.data());
    return p.string();
  }
};

void expect_disk(const Particles& p, std::size_t k, double x, double y, double r, double density) {
  ASSERT_LT(k, p.size());
  EXPECT_EQ(p.x[k], x) << k;
  EXPECT_EQ(p.y[k], y) << k;
  EXPECT_EQ(p.radius[k], r) << k;
  EXPECT_DOUBLE_EQ(p.mass[k], density * std::numbers::pi * r * r) << k;
  EXPECT_DOUBLE_EQ(p.inertia[k], 0.5 * p.mass[k] * r * r) << k;
}

// --- CSV: good files -----------------------------------------------------------------------------

TEST_F(FilePacking, CsvWithHeaderCommentsBlankLinesAndSpacesReadsExactly) {
  const std::string path = write("disks.csv", "# a packing from a spreadsheet\n"
                                              "x, y, r\n"
                                              "\n"
                                              "0,0,0.5\n"
                                              "  1.1 ,\t0.1,  0.625  \r\n"
                                              "   # an indented comment\n"
                                              "\t\n"
                                              "+2.25,-0.3,3.75e-1\n"
                                              "-1e3, .5, 5.\n"
                                              "0.1, 0.2, 0.30000000000000004"); // no final newline
  const Particles p = read_packing_file(path, 2500);
  ASSERT_EQ(p.size(), 5u);
  expect_disk(p, 0, 0.0, 0.0, 0.5, 2500);
  expect_disk(p, 1, 1.1, 0.1, 0.625, 2500);
  expect_disk(p, 2, 2.25, -0.3, 0.375, 2500);
  expect_disk(p, 3, -1000.0, 0.5, 5.0, 2500);
  expect_disk(p, 4, 0.1, 0.2, 0.30000000000000004, 2500);
}

TEST_F(FilePacking, CsvWithoutHeaderAndWithByteOrderMark) {
  const Particles p = read_packing_file(write("a.txt", "1,2,3\n4,5,6\n"), 1000);
  ASSERT_EQ(p.size(), 2u);
  expect_disk(p, 1, 4, 5, 6, 1000);

  const Particles q = read_packing_file(write("bom.csv", "\xEF\xBB\xBFx,y,radius\r\n7,8,9\r\n"), 1);
  ASSERT_EQ(q.size(), 1u);
  expect_disk(q, 0, 7, 8, 9, 1);
}

TEST_F(FilePacking, MillionDisksReadQuicklyAndADuplicateAtTheFarEndIsFound) {
  constexpr int n = 1000000;
  std::string text = "x,y,r\n";
  text.reserve(32 * n);
  for (int k = 0; k < n; ++k)
    text += std::to_string(k % 1000) + ".5, " + std::to_string(k / 1000) + ".25, 0.5\n";
  const std::string path = write("big.csv", text);

  const auto start = std::chrono::steady_clock::now();
  const Particles p = read_packing_file(path, 2600);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ASSERT_EQ(p.size(), static_cast<std::size_t>(n));
  expect_disk(p, n - 1, 999.5, 999.25, 0.5, 2600);
  std::cout << "read " << n << " disks in " << seconds << " s\n";

  // Line 2 holds the first disk, line n + 1 the last; the repeat goes to line n + 2.
  text += "0.5, 0.25, 0.75\n";
  EXPECT_HAS(error_of(write("big_dup.csv", text)),
             ":" + std::to_string(n + 2) +
                 ": disk at (0.5, 0.25) has the same centre as the disk "
                 "on line 2");
}

// --- CSV: each kind of malformed row -------------------------------------------------------------

TEST_F(FilePacking, WrongFieldCountNamesTheLine) {
  const std::string path = write("two.csv", "x,y,r\n0,0,1\n1, 2\n");
  EXPECT_EQ(error_of(path), path + ":3: expected 3 fields x, y, r, got 2");
  EXPECT_HAS(csv_error("0,0,1\n\n1,2,3,4\n"), "bad.csv:3: expected 3 fields x, y, r, got 4");
  EXPECT_HAS(csv_error("0,0,1\n1,2,3,\n"), "bad.csv:2: expected 3 fields x, y, r, got 4");
  // Space-separated columns are one field; the message says what the separator is.
  EXPECT_HAS(csv_error("1 2 3\n"), "bad.csv:1: expected 3 fields x, y, r, got 1 (fields are "
                                   "separated by commas)");
}

TEST_F(FilePacking, FieldThatIsNotANumberIsQuoted) {
  EXPECT_HAS(csv_error("x,y,r\n0,0,1\n1,abc,1\n"), "bad.csv:3: y is not a number: \"abc\"");
  EXPECT_HAS(csv_error("0,0,1\n1,2,1.5e\n"), "bad.csv:2: r is not a number: \"1.5e\"");
  EXPECT_HAS(csv_error("1,,1\n"), "bad.csv:1: y is not a number: \"\"");
  EXPECT_HAS(csv_error("0x10,0,1\n"), "bad.csv:1: x is not a number: \"0x10\"");
  EXPECT_HAS(csv_error("+-1,0,1\n"), "bad.csv:1: x is not a number: \"+-1\"");
  EXPECT_HAS(csv_error("1,2,3 # radius\n"), "bad.csv:1: r is not a number: \"3 # radius\"");
  // A header is only the first row: later, words are malformed rows.
  EXPECT_HAS(csv_error("0,0,1\nx,y,r\n"), "bad.csv:2: x is not a number: \"x\"");
  // A first row mixing words and numbers is data, not a header.
  EXPECT_HAS(csv_error("x,2,3\n"), "bad.csv:1: x is not a number: \"x\"");
  EXPECT_HAS(csv_error("1e999,0,1\n"), "bad.csv:1: x is out of the range of a double: \"1e999\"");
}

TEST_F(FilePacking, NanAndInfinityAreRefused) {
  EXPECT_HAS(csv_error("0,0,1\nnan,0,1\n"), "bad.csv:2: x is not finite: \"nan\"");
  EXPECT_HAS(csv_error("0,0,1\n\n0,-inf,1\n"), "bad.csv:3: y is not finite: \"-inf\"");
  EXPECT_HAS(csv_error("0,0,Infinity\n"), "bad.csv:1: r is not finite: \"Infinity\"");
  // Not a header either: nan and inf read as numbers.
  EXPECT_HAS(csv_error("nan,inf,nan\n"), "bad.csv:1: x is not finite: \"nan\"");
}

TEST_F(FilePacking, RadiusMustBePositive) {
  EXPECT_HAS(csv_error("0,0,1\n1,1,0\n"), "bad.csv:2: radius must be > 0, got \"0\"");
  EXPECT_HAS(csv_error("0,0,-0.5\n"), "bad.csv:1: radius must be > 0, got \"-0.5\"");
  EXPECT_HAS(csv_error("0,0,-0\n"), "bad.csv:1: radius must be > 0, got \"-0\"");
}

TEST_F(FilePacking, SingleBadLineHasNoSummary) {
  const std::string msg = csv_error("0,0,1\n1,1,0\n2,2,1\n");
  EXPECT_EQ(msg.find("in all"), std::string::npos) << msg;
}

// --- CSV: whole-file problems --------------------------------------------------------------------

TEST_F(FilePacking, EveryMalformedLineIsCounted) {
  const std::string path = write("many.csv", "x,y,r\n"    // 1
                                             "0,0,1\n"    // 2
                                             "1,0,1\n"    // 3
                                             "# note\n"   // 4
                                             "\n"         // 5
                                             "2,0,1\n"    // 6
                                             "3,0\n"      // 7
                                             "4,0,1\n"    // 8
                                             "5,zero,1\n" // 9
                                             "6,0,1\n"    // 10
                                             "7,0,1\n"    // 11
                                             "8,0,-1\n"   // 12
                                             "9,0,1\n");  // 13
  EXPECT_EQ(error_of(path), path + ":7: expected 3 fields x, y, r, got 2; 3 malformed lines in "
                                   "all (lines 7, 9, 12)");
}

TEST_F(FilePacking, AtMostTenBadLinesAreListed) {
  std::string text;
  for (int k = 0; k < 25; ++k)
    text += "bad\n";
  EXPECT_HAS(csv_error("0,0,1\n" + text),
             "bad.csv:2: expected 3 fields x, y, r, got 1; 25 malformed lines in all (lines 2, 3, "
             "4, 5, 6, 7, 8, 9, 10, 11, ...)");
}

TEST_F(FilePacking, DuplicateCentresNameBothLines) {
  const std::string path = write("dup.csv", "x,y,r\n"
                                            "0,0,1\n"    // 2
                                            "2.5,1,1\n"  // 3
                                            "4,0,1\n"    // 4
                                            "2.5,1,2\n"  // 5
                                            "-0,0,3\n"); // 6: -0 is the same place as 0
  EXPECT_EQ(error_of(path), path + ":5: disk at (2.5, 1) has the same centre as the disk on line "
                                   "3; 2 disks in all repeat an earlier centre");
  EXPECT_HAS(csv_error("1,1,1\n2,2,1\n1,1,1\n1,1,1\n"),
             "bad.csv:3: disk at (1, 1) has the same centre as the disk on line 1; 2 disks");
}

TEST_F(FilePacking, EmptyFileOrNoDisksIsAnError) {
  const std::string empty = write("empty.csv", "");
  EXPECT_EQ(error_of(empty), empty + ": no disks (empty, or only comments)");
  EXPECT_HAS(csv_error("# nothing\n\n  \n"), "bad.csv: no disks (empty, or only comments)");
  EXPECT_HAS(csv_error("x,y,r\n# nothing\n"), "bad.csv: no disks, only a header");
}

TEST_F(FilePacking, MissingFileOrFolderCannotBeOpened) {
  const std::string missing = (base_ / "nowhere.csv").string();
  EXPECT_HAS(error_of(missing), missing + ": cannot open");
  const std::string missing_h5 = (base_ / "nowhere.h5").string();
  EXPECT_HAS(error_of(missing_h5), missing_h5 + ": cannot open");
  EXPECT_HAS(error_of(base_.string()), base_.string() + ": cannot open (is a directory)");
}

TEST_F(FilePacking, BadDensityIsNotAFileError) {
  const std::string path = write("ok.csv", "0,0,1\n");
  EXPECT_THROW(read_packing_file(path, 0), std::invalid_argument);
  EXPECT_THROW(read_packing_file(path, -1), std::invalid_argument);
  EXPECT_THROW(read_packing_file(path, std::nan("")), std::invalid_argument);
}

// --- HDF5 ----------------------------------------------------------------------------------------

TEST_F(FilePacking, ResultH5RoundTripsExactly) {
  const Model m = tiny_model();
  StaticOutput out;
  out.model = &m;
  out.displacement.assign(3 * m.particles.size(), 0.0);
  out.bond_forces.assign(m.bonds.size(), BondForce{});
  write_static_result(base_.string(), out);

  H5E_auto2_t func_before = nullptr;
  void* data_before = nullptr;
  H5Eget_auto2(H5E_DEFAULT, &func_before, &data_before);

  const Particles p = read_packing_file((base_ / "result.h5").string(), 2600);
  ASSERT_EQ(p.size(), m.particles.size());
  EXPECT_EQ(p.x, m.particles.x);
  EXPECT_EQ(p.y, m.particles.y);
  EXPECT_EQ(p.radius, m.particles.radius);
  EXPECT_EQ(p.mass, m.particles.mass);
  EXPECT_EQ(p.inertia, m.particles.inertia);

  // The other spellings of the extension name HDF5 files too.
  fs::copy_file(base_ / "result.h5", base_ / "copy.HDF5");
  EXPECT_EQ(read_packing_file((base_ / "copy.HDF5").string(), 2600).x, m.particles.x);

  H5E_auto2_t func_after = nullptr;
  void* data_after = nullptr;
  H5Eget_auto2(H5E_DEFAULT, &func_after, &data_after);
  EXPECT_EQ(func_after, func_before);
  EXPECT_EQ(data_after, data_before);
}

TEST_F(FilePacking, WrongShapesAreReportedQuietly) {
  testing::internal::CaptureStderr();
  const std::string four_cols =
      write_h5("cols.h5", {2, 4}, {0, 0, 0, 0, 1, 1, 1, 1}, {2}, {0.5, 0.5});
  EXPECT_EQ(error_of(four_cols), four_cols + ": /particles/position: expected n x 2 (disks) or "
                                             "n x 3 (spheres) doubles, got 2 x 4");
  const std::string flat = write_h5("flat.h5", {4}, {0, 0, 1, 1}, {2}, {0.5, 0.5});
  EXPECT_EQ(error_of(flat), flat + ": /particles/position: expected n x 2 (disks) or n x 3 "
                                   "(spheres) doubles, got 4");
  const std::string short_radius = write_h5("short.h5", {2, 2}, {0, 0, 1, 1}, {1}, {0.5});
  EXPECT_EQ(error_of(short_radius),
            short_radius +
                ": /particles/radius: expected 2 doubles (n, as in /particles/position), got 1");
  const std::string column_radius = write_h5("column.h5", {2, 2}, {0, 0, 1, 1}, {2, 1}, {0.5, 0.5});
  EXPECT_HAS(error_of(column_radius), ": /particles/radius: expected 2 doubles");
  EXPECT_HAS(error_of(column_radius), "got 2 x 1");
  const std::string empty = write_h5("empty.h5", {0, 2}, {}, {0}, {});
  EXPECT_EQ(error_of(empty), empty + ": no disks (/particles/position is empty)");
  const std::string no_spheres = write_h5("empty3.h5", {0, 3}, {}, {0}, {});
  EXPECT_EQ(error_of(no_spheres), no_spheres + ": no spheres (/particles/position is empty)");
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
}

TEST_F(FilePacking, MissingDatasetsAndForeignFilesAreReportedQuietly) {
  testing::internal::CaptureStderr();
  const fs::path no_group = base_ / "no_group.h5";
  {
    H5 file(H5Fcreate(no_group.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose);
    ASSERT_TRUE(file.ok());
  }
  EXPECT_HAS(error_of(no_group.string()), no_group.string() + ": no group /particles");

  const fs::path no_radius = base_ / "no_radius.h5";
  {
    H5 file(H5Fcreate(no_radius.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose);
    ASSERT_TRUE(file.ok());
    hdf5::create_group(file.get(), "/particles");
    const std::vector<double> pos = {0, 0};
    hdf5::write_dataset(file.get(), "/particles/position", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE,
                        {1, 2}, pos.data());
  }
  EXPECT_HAS(error_of(no_radius.string()), no_radius.string() + ": no dataset /particles/radius");

  const fs::path text = base_ / "text.h5";
  {
    H5 file(H5Fcreate(text.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose);
    ASSERT_TRUE(file.ok());
    hdf5::create_group(file.get(), "/particles");
    const std::vector<std::int8_t> chars(4, 'a');
    H5 type(H5Tcopy(H5T_C_S1), H5Tclose);
    hdf5::write_dataset(file.get(), "/particles/position", type.get(), type.get(), {2, 2},
                        chars.data());
  }
  EXPECT_EQ(error_of(text.string()), text.string() + ": /particles/position: expected n x 2 "
                                                     "(disks) or n x 3 (spheres) doubles, got "
                                                     "non-numeric data");

  const std::string not_hdf5 = write("not.h5", "x,y,r\n0,0,1\n");
  EXPECT_HAS(error_of(not_hdf5), not_hdf5 + ": cannot open as HDF5");

  // The other way round: an HDF5 file under a CSV name gets a hint, not a page of bad lines.
  const Model m = tiny_model();
  StaticOutput out;
  out.model = &m;
  out.displacement.assign(3 * m.particles.size(), 0.0);
  out.bond_forces.assign(m.bonds.size(), BondForce{});
  write_static_result(base_.string(), out);
  fs::copy_file(base_ / "result.h5", base_ / "result.csv");
  EXPECT_HAS(error_of((base_ / "result.csv").string()), "this is an HDF5 file");
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
}

TEST_F(FilePacking, BadValuesInHdf5AreNamedByParticle) {
  const std::string bad_radius = write_h5("r.h5", {2, 2}, {0, 0, 1, 1}, {2}, {0.5, -0.5});
  EXPECT_EQ(error_of(bad_radius),
            bad_radius + ": particle 1 (0-based): radius must be finite and > 0, got -0.5");
  const std::string nan_pos = write_h5("nan.h5", {2, 2}, {0, 0, 1, std::nan("")}, {2}, {1, 1});
  EXPECT_HAS(error_of(nan_pos), nan_pos + ": particle 1 (0-based): position (1, nan)");
  const std::string dup = write_h5("dup.h5", {3, 2}, {0, 0, 1, 1, 0, 0}, {3}, {0.5, 0.5, 0.5});
  EXPECT_EQ(error_of(dup), dup + ": particles 0 and 2 (0-based) have the same centre (0, 0)");
  // Spheres (n x 3) are named by their three coordinates.
  const std::string nan_z = write_h5("nan3.h5", {2, 3}, {0, 0, 0, 1, 1, std::nan("")}, {2}, {1, 1});
  EXPECT_HAS(error_of(nan_z), nan_z + ": particle 1 (0-based): position (1, 1, nan)");
  const std::string dup3 =
      write_h5("dup3.h5", {3, 3}, {0, 0, 1, 0, 0, 2, 0, 0, 1}, {3}, {0.5, 0.5, 0.5});
  EXPECT_EQ(error_of(dup3), dup3 + ": particles 0 and 2 (0-based) have the same centre (0, 0, 1)");
}

// n x 3 positions are spheres: the values exactly, the sphere's mass and inertia
// (4/3 pi r^3 rho, 2/5 m r^2), and a 3D model (z filled) where n x 2 gives disks.
TEST_F(FilePacking, SpheresFromHdf5ReadExactly) {
  const std::string path =
      write_h5("spheres.h5", {2, 3}, {0, 0, 0, 1, 0.5, 0.25}, {2}, {0.5, 0.125});
  const Particles p = read_packing_file(path, 2000);
  ASSERT_EQ(p.size(), 2u);
  EXPECT_TRUE(p.is_3d());
  EXPECT_EQ(p.x[1], 1);
  EXPECT_EQ(p.y[1], 0.5);
  EXPECT_EQ(p.z[1], 0.25);
  EXPECT_EQ(p.radius[1], 0.125);
  const double r = 0.125, m = 2000 * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  EXPECT_DOUBLE_EQ(p.mass[1], m);
  EXPECT_DOUBLE_EQ(p.inertia[1], 0.4 * m * r * r);
  EXPECT_FALSE(
      read_packing_file(write_h5("disks.h5", {2, 2}, {0, 0, 1, 0}, {2}, {0.5, 0.5}), 2000).is_3d());
}

} // namespace

// --- read by parts (read_packing_piece), ranks as threads ----------------------------------------

namespace {
// Each rank's piece, or each rank's message.
struct PieceRead {
  std::vector<PackingPiece> pieces;
  std::vector<std::string> errors;
};
PieceRead read_by_parts(const std::string& path, int ranks, double density = 2600) {
  PieceRead out{std::vector<PackingPiece>(ranks), std::vector<std::string>(ranks)};
  test::ThreadRanks::run(ranks, [&](Exchange& ex) {
    try {
      out.pieces[ex.rank()] = read_packing_piece(path, density, ex);
    } catch (const PackingFileError& e) {
      out.errors[ex.rank()] = e.what();
    }
  });
  return out;
}

void expect_pieces_are_the_file(const std::string& path, int ranks) {
  SCOPED_TRACE(std::to_string(ranks) + " ranks");
  const Particles whole = read_packing_file(path, 2600);
  const PieceRead got = read_by_parts(path, ranks);
  std::size_t seen = 0, holding = 0;
  for (const PackingPiece& piece : got.pieces) {
    holding += piece.particles.size() > 0;
    EXPECT_EQ(piece.total, static_cast<std::int64_t>(whole.size()));
    for (std::size_t k = 0; k < piece.particles.size(); ++k) {
      const auto id = static_cast<std::size_t>(piece.id[k]);
      ASSERT_EQ(id, seen + k) << "ids run in file order, rank after rank";
      EXPECT_EQ(piece.particles.x[k], whole.x[id]);
      EXPECT_EQ(piece.particles.y[k], whole.y[id]);
      EXPECT_EQ(piece.particles.radius[k], whole.radius[id]);
      EXPECT_EQ(piece.particles.mass[k], whole.mass[id]);
    }
    seen += piece.particles.size();
  }
  EXPECT_EQ(seen, whole.size());
  if (whole.size() > 30 && ranks > 1) {
    EXPECT_GE(holding, 2u) << "one rank read it all";
  }
}
} // namespace

// Each rank reads the lines that start in its share of the bytes: a header, comments, blank
// lines, a byte order mark and CRLF ends are read as one process reads them, also when the first
// line with content lies in a later rank's share.
TEST_F(FilePacking, ReadByPartsIsTheFileInOrder) {
  std::string many = "\xEF\xBB\xBFx, y, r\r\n";
  for (int k = 0; k < 40; ++k)
    many += std::to_string(k) + ".5, " + std::to_string(k % 7) + ", 0.25\r\n" +
            (k % 9 ? "" : "# c\n\n");
  const std::string late_header =
      std::string(300, '#') + "\n# long preamble\nx,y,r\n1,2,0.5\n3,4,0.5\n";
  for (const std::string& path :
       {write("many.csv", many), write("late.csv", late_header), write("one.csv", "7,8,9")})
    for (int ranks : {1, 2, 3, 5, 8})
      expect_pieces_are_the_file(path, ranks);
}

// A bad file, whichever rank's share holds the fault, gives every rank the one-process message.
TEST_F(FilePacking, ReadByPartsFailsWithTheOneProcessMessage) {
  std::string rows;
  for (int k = 0; k < 30; ++k)
    rows += std::to_string(k) + ",0,0.4\n";
  const std::string cases[] = {
      rows + "1,2\n",               // a short row in the last share
      "x,y,r\n" + rows + "x,y,r\n", // a second header is a bad row
      "29,0,1\n" + rows,            // a centre repeated far apart (first and last rows)
      "# only a comment\n",
      rows + "5,5,-1\n" + rows.substr(0, 12),
  };
  int n = 0;
  for (const std::string& text : cases) {
    const std::string path = write("bad" + std::to_string(n++) + ".csv", text);
    const std::string expected = error_of(path);
    for (int ranks : {2, 3, 6}) {
      const PieceRead got = read_by_parts(path, ranks);
      for (const std::string& e : got.errors)
        EXPECT_EQ(e, expected) << ranks << " ranks";
    }
  }
}

// An HDF5 file's rows are shared out the same way; a bad value anywhere gives the one message.
TEST_F(FilePacking, ReadByPartsSharesHdf5Rows) {
  std::vector<double> xy, r;
  for (int k = 0; k < 17; ++k) {
    xy.push_back(k * 1.5), xy.push_back(k % 4), r.push_back(0.5 + 0.01 * k);
  }
  const std::string good = write_h5("good.h5", {17, 2}, xy, {17}, r);
  for (int ranks : {1, 2, 3, 4})
    expect_pieces_are_the_file(good, ranks);
  r[15] = std::nan("");
  const std::string bad = write_h5("bad.h5", {17, 2}, xy, {17}, r);
  const std::string expected = error_of(bad);
  for (const std::string& e : read_by_parts(bad, 3).errors)
    EXPECT_EQ(e, expected);
}
