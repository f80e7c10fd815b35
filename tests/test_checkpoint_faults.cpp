// Faults in checkpoints: a checkpoint.h5 that is damaged (random bytes in any dataset's data, a
// truncated file), edited (a dataset rewritten through HDF5, whose own filter checksum is then
// valid; an attribute changed; the case text swapped), consistent-looking but wrong (counts that
// disagree with the arrays, the step, the model), non-finite, or written by a bdem without
// checksums is refused with a message naming what is wrong; `bdem resume` exits 2 on it and
// checks its options as `bdem explicit` does. The intact checkpoint still resumes.
#include <gtest/gtest.h>
#include <hdf5.h>
#include <openssl/evp.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <random>
#include <sstream>
#include <tuple>

#include "drivers/run_cutting.hpp"
#include "io/CaseFile.hpp"
#include "io/Checkpoint.hpp"
#include "io/Hdf5File.hpp"
#include "tests/builders.hpp"
#include "tests/run_bdem.hpp"

using namespace bdem;
namespace fs = std::filesystem;

namespace {

#define EXPECT_HAS(msg, part) EXPECT_NE((msg).find(part), std::string::npos) << (msg)

// A cutting run: disks, bonds (some broken by the checkpoint), contacts, the cutter's wall
// contacts and the driver's own state all travel in its checkpoint.
const std::string kCase = test::rock_case(60, 30) +
                          "ks_ratio = 0.2\ndwr = 0.5\ntensile_strength = 2e6\ncohesion = 4e6\n"
                          "friction_angle = 30.0\n[test]\ntype = \"cutting\"\ncut_depth = 6.0\n"
                          "cut_length = 10.0\n[explicit]\ndamping = 0.1\nsafety = 0.25\n";
constexpr long kStep = 6000; // the checkpoint's step

class CheckpointFaults : public ::testing::Test {
protected:
  fs::path base_ = fs::temp_directory_path() / ("bdem_cp_faults_" + std::to_string(::getpid()));
  fs::path intact_ = base_ / "run" / "checkpoint.h5";
  fs::path work_ = base_ / "work" / "checkpoint.h5";

  void SetUp() override {
    fs::remove_all(base_);
    ExplicitRunOptions o;
    o.out_dir = (base_ / "run").string();
    o.checkpoint_every = kStep;
    o.stop_after = kStep; // as if killed right after the checkpoint
    run_cutting_case(parse_case(kCase, "cut.toml"), o);
    ASSERT_TRUE(fs::exists(intact_));
  }
  void TearDown() override { fs::remove_all(base_); }

  /// A fresh copy of the intact checkpoint at work_, to damage.
  void fresh() {
    fs::remove_all(work_.parent_path());
    fs::create_directories(work_.parent_path());
    fs::copy_file(intact_, work_);
  }
  /// The checkpoint `c` written (with valid checksums) at work_.
  void write(const Checkpoint& c) {
    fs::remove_all(work_.parent_path());
    write_checkpoint(work_.parent_path(), c);
  }
};

/// Why the checkpoint at `file` cannot be resumed, from reading it and resuming one step from it;
/// empty when it resumes.
std::string refusal(const fs::path& file) {
  try {
    const Checkpoint cp = read_checkpoint(file);
    ExplicitRunOptions o;
    o.out_dir = (file.parent_path() / "resumed").string();
    o.resume = &cp;
    o.stop_after = cp.state.count("run/steps") + 1;
    run_cutting_case(parse_case(cp.case_toml, file.string()), o);
    return {};
  } catch (const std::exception& e) {
    return std::string("refused: ") + e.what();
  }
}

// --- what the tests find in and do to the HDF5 file ---------------------------------------------

herr_t add_dataset(hid_t, const char* name, const H5O_info_t* info, void* out) {
  if (info->type == H5O_TYPE_DATASET)
    static_cast<std::vector<std::string>*>(out)->push_back(std::string("/") + name);
  return 0;
}

std::vector<std::string> datasets(const fs::path& file) {
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  std::vector<std::string> paths;
  H5Ovisit(f, H5_INDEX_NAME, H5_ITER_INC, add_dataset, &paths);
  H5Fclose(f);
  return paths;
}

/// Where a dataset's data lie in the file: each chunk's bytes (which end in its Fletcher32
/// checksum), or the one extent of contiguous data.
std::vector<std::pair<haddr_t, hsize_t>> data_extents(const fs::path& file,
                                                      const std::string& path) {
  std::vector<std::pair<haddr_t, hsize_t>> out;
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  const hid_t d = H5Dopen2(f, path.c_str(), H5P_DEFAULT);
  const hid_t dcpl = H5Dget_create_plist(d);
  if (H5Pget_layout(dcpl) == H5D_CHUNKED) {
    const hid_t space = H5Dget_space(d);
    hsize_t chunks = 0;
    H5Dget_num_chunks(d, space, &chunks);
    for (hsize_t k = 0; k < chunks; ++k) {
      hsize_t offset[1], size = 0;
      unsigned mask = 0;
      haddr_t addr = HADDR_UNDEF;
      H5Dget_chunk_info(d, space, k, offset, &mask, &addr, &size);
      if (addr != HADDR_UNDEF && size > 0) out.emplace_back(addr, size);
    }
    H5Sclose(space);
  } else if (H5Pget_layout(dcpl) == H5D_CONTIGUOUS) {
    const haddr_t addr = H5Dget_offset(d);
    if (addr != HADDR_UNDEF && H5Dget_storage_size(d) > 0)
      out.emplace_back(addr, H5Dget_storage_size(d));
  }
  H5Pclose(dcpl);
  H5Dclose(d);
  H5Fclose(f);
  return out;
}

void flip_byte(const fs::path& file, std::uint64_t at, unsigned char mask) {
  std::fstream f(file, std::ios::in | std::ios::out | std::ios::binary);
  f.seekg(static_cast<std::streamoff>(at));
  const auto byte = static_cast<unsigned char>(f.get());
  f.seekp(static_cast<std::streamoff>(at));
  f.put(static_cast<char>(byte ^ mask));
  ASSERT_TRUE(f.good()) << "cannot change byte " << at << " of " << file;
}

std::string sha256(const void* data, std::size_t n) {
  unsigned char md[EVP_MAX_MD_SIZE];
  unsigned len = 0;
  EVP_Digest(data, n, md, &len, EVP_sha256(), nullptr);
  std::string hex;
  char two[3];
  for (unsigned k = 0; k < len; ++k) {
    std::snprintf(two, sizeof two, "%02x", md[k]);
    hex += two;
  }
  return hex;
}

/// A dataset's elements as raw native bytes, in its own memory type (double, int64 or char).
struct Raw {
  hid_t type;
  std::size_t size;
};
Raw raw_type(const std::string& path) {
  if (path.rfind("/real/", 0) == 0) return {H5T_NATIVE_DOUBLE, 8};
  if (path.rfind("/integer/", 0) == 0) return {H5T_NATIVE_INT64, 8};
  return {H5T_NATIVE_UCHAR, 1};
}
std::vector<unsigned char> read_raw(hid_t f, const std::string& path) {
  const Raw t = raw_type(path);
  const hid_t d = H5Dopen2(f, path.c_str(), H5P_DEFAULT);
  const hid_t s = H5Dget_space(d);
  std::vector<unsigned char> v(static_cast<std::size_t>(H5Sget_simple_extent_npoints(s)) * t.size);
  if (!v.empty()) H5Dread(d, t.type, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
  H5Sclose(s);
  H5Dclose(d);
  return v;
}
void write_raw(hid_t f, const std::string& path, const std::vector<unsigned char>& v) {
  const hid_t d = H5Dopen2(f, path.c_str(), H5P_DEFAULT);
  ASSERT_GE(H5Dwrite(d, raw_type(path).type, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), 0);
  H5Dclose(d);
}

/// A string attribute of `object`, read and written in its own (fixed-length) type.
std::string read_text_attribute(hid_t object, const char* name) {
  const hid_t a = H5Aopen(object, name, H5P_DEFAULT);
  const hid_t t = H5Aget_type(a);
  std::string v(H5Tget_size(t), '\0');
  H5Aread(a, t, v.data());
  H5Tclose(t);
  H5Aclose(a);
  return v;
}
void write_text_attribute(hid_t object, const char* name, const std::string& v) {
  const hid_t a = H5Aopen(object, name, H5P_DEFAULT);
  const hid_t t = H5Aget_type(a);
  ASSERT_EQ(H5Tget_size(t), v.size());
  ASSERT_GE(H5Awrite(a, t, v.data()), 0);
  H5Tclose(t);
  H5Aclose(a);
}

/// Rewrites `path` with `edit` applied to its values and then, as a careful forger would, its
/// sha256 attribute and the root's content_sha256 to match (the manifest as docs/explicit.md
/// describes it): only the checks of what the values mean are left to catch it.
void forge(const fs::path& file, const std::string& path,
           const std::function<void(std::vector<unsigned char>&)>& edit) {
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  std::vector<unsigned char> v = read_raw(f, path);
  edit(v);
  write_raw(f, path, v);
  const hid_t d = H5Dopen2(f, path.c_str(), H5P_DEFAULT);
  write_text_attribute(d, "sha256", sha256(v.data(), v.size()));
  H5Dclose(d);
  std::map<std::string, std::string> lines;
  std::vector<std::string> paths;
  H5Ovisit(f, H5_INDEX_NAME, H5_ITER_INC, add_dataset, &paths);
  for (const std::string& p : paths) {
    const hid_t e = H5Dopen2(f, p.c_str(), H5P_DEFAULT);
    lines[p] = std::to_string(read_raw(f, p).size() / raw_type(p).size) + ' ' +
               read_text_attribute(e, "sha256");
    H5Dclose(e);
  }
  std::string text = "bdem checkpoint format 2\n";
  for (const auto& [p, line] : lines)
    text += p + ' ' + line + '\n';
  text += "case " + read_text_attribute(f, "case_sha256") + "\n";
  write_text_attribute(f, "content_sha256", sha256(text.data(), text.size()));
  H5Fclose(f);
}

template <class T>
std::function<void(std::vector<unsigned char>&)> set_value(std::size_t k, T value) {
  return [=](std::vector<unsigned char>& v) {
    std::memcpy(v.data() + k * sizeof(T), &value, sizeof(T));
  };
}

/// The case text with `key`'s value (its first line `key = ...`) replaced.
void set_key(std::string& toml, const std::string& key, const std::string& value) {
  const auto at = toml.find("\n" + key + " = ");
  ASSERT_NE(at, std::string::npos) << key << " in\n" << toml;
  const auto from = at + key.size() + 4;
  toml.replace(from, toml.find('\n', from) - from, value);
}

using bdem_test::CliRun;
CliRun bdem_cli(const std::string& args) {
  return bdem_test::run_bdem(args);
}

} // namespace

TEST_F(CheckpointFaults, IntactCheckpointResumesAndHoldsEveryKind) {
  EXPECT_EQ(refusal(intact_), "");
  const Checkpoint cp = read_checkpoint(intact_);
  EXPECT_EQ(cp.state.count("run/steps"), kStep);
  // The faults below reach every kind of state: broken bonds, contacts, wall contacts.
  EXPECT_GT(cp.state.count("bonds/broken_count"), 0);
  EXPECT_FALSE(cp.state.ints("contacts/i").empty());
  EXPECT_FALSE(cp.state.ints("segments/wall").empty());
}

TEST_F(CheckpointFaults, RandomBytesInAnyDatasetAreRefusedNamingIt) {
  std::mt19937_64 rng(16003);
  int damaged = 0;
  for (const std::string& path : datasets(intact_)) {
    const auto extents = data_extents(intact_, path);
    if (extents.empty()) continue; // an empty array: no bytes to damage
    for (int k = 0; k < 3; ++k) {
      const auto& [addr, size] = extents[rng() % extents.size()];
      const std::uint64_t at = addr + rng() % size;
      fresh();
      flip_byte(work_, at, static_cast<unsigned char>(1 + rng() % 255));
      const std::string why = refusal(work_);
      EXPECT_HAS(why, "refused") << " after byte " << at << " of " << path << " changed";
      EXPECT_HAS(why, path);
      ++damaged;
    }
  }
  EXPECT_GT(damaged, 60);
}

TEST_F(CheckpointFaults, DatasetsRewrittenThroughHdf5AreRefusedNamingThem) {
  // HDF5 computes a valid Fletcher32 checksum for what it writes: the values' own checksums catch
  // the change.
  const std::vector<std::string> paths = {"/real/disks.ux",       "/real/run.energies",
                                          "/integer/run.steps",   "/integer/bonds.broken",
                                          "/real/driver.history", "/case_toml"};
  for (const std::string& path : paths) {
    fresh();
    const hid_t f = H5Fopen(work_.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    std::vector<unsigned char> v = read_raw(f, path);
    ASSERT_FALSE(v.empty()) << path;
    v[v.size() / 2] ^= 0x04; // a small change of one value
    write_raw(f, path, v);
    H5Fclose(f);
    const std::string why = refusal(work_);
    EXPECT_HAS(why, "refused");
    EXPECT_HAS(why, path);
  }
}

TEST_F(CheckpointFaults, EditedAttributesAreRefusedNamingThem) {
  // Every attribute of the root and of each dataset, changed in one character or by one.
  std::vector<std::pair<std::string, std::string>> attributes; // (object, attribute)
  {
    const hid_t f = H5Fopen(intact_.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    std::vector<std::string> objects = datasets(intact_);
    objects.insert(objects.begin(), "/");
    for (const std::string& o : objects) {
      const hid_t h = H5Oopen(f, o.c_str(), H5P_DEFAULT);
      H5O_info_t info;
      H5Oget_info(h, &info);
      for (hsize_t k = 0; k < info.num_attrs; ++k) {
        char name[256];
        H5Aget_name_by_idx(h, ".", H5_INDEX_NAME, H5_ITER_INC, k, name, sizeof name, H5P_DEFAULT);
        attributes.emplace_back(o, name);
      }
      H5Oclose(h);
    }
    H5Fclose(f);
  }
  ASSERT_GT(attributes.size(), 3u) << "no checksums or format in the file";
  for (const auto& [object, name] : attributes) {
    fresh();
    const hid_t f = H5Fopen(work_.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    const hid_t h = H5Oopen(f, object.c_str(), H5P_DEFAULT);
    const hid_t a = H5Aopen(h, name.c_str(), H5P_DEFAULT);
    const hid_t t = H5Aget_type(a);
    std::vector<unsigned char> v(H5Tget_size(t));
    H5Aread(a, t, v.data());
    if (H5Tget_class(t) == H5T_STRING)
      v[0] = v[0] == 'a' ? 'b' : 'a'; // a digest stays a hex digest
    else
      v[0] ^= 1;
    H5Awrite(a, t, v.data());
    H5Tclose(t);
    H5Aclose(a);
    H5Oclose(h);
    H5Fclose(f);
    const std::string why = refusal(work_);
    EXPECT_HAS(why, "refused") << " with " << object << " attribute " << name << " edited";
    EXPECT_HAS(why, name);
    if (object != "/") {
      EXPECT_HAS(why, object);
    }
  }
}

TEST_F(CheckpointFaults, TruncatedFileIsRefused) {
  const auto size = fs::file_size(intact_);
  std::mt19937_64 rng(16004);
  std::vector<std::uintmax_t> lengths = {0, 1, 512, size / 2, size - 1};
  for (int k = 0; k < 4; ++k)
    lengths.push_back(rng() % size);
  for (const auto n : lengths) {
    fresh();
    fs::resize_file(work_, n);
    EXPECT_HAS(refusal(work_), "refused") << " at length " << n << " of " << size;
  }
}

TEST_F(CheckpointFaults, CaseTextSwappedInTheFileIsRefused) {
  // Another valid case, of the same model, in place of /case_toml: its checksum and the case's do
  // not match it.
  const std::string other = kCase + "max_steps = 7000\n";
  fresh();
  const hid_t f = H5Fopen(work_.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  H5Ldelete(f, "/case_toml", H5P_DEFAULT);
  hdf5::write_dataset(f, "/case_toml", H5T_STD_U8LE, H5T_NATIVE_UCHAR, {other.size()},
                      other.data());
  H5Fclose(f);
  const std::string why = refusal(work_);
  EXPECT_HAS(why, "refused");
  EXPECT_HAS(why, "/case_toml");
}

// Written through write_checkpoint (or forged with every checksum to match): only what the values
// mean can tell these from a true checkpoint.
TEST_F(CheckpointFaults, ConsistentLookingWrongStateIsRefusedNamingTheQuantity) {
  const Checkpoint intact = read_checkpoint(intact_);
  const auto& st = intact.state;
  const double dt = st.scalar("run/dt");
  struct Fault {
    const char* what;
    std::function<void(Checkpoint&)> edit;
    const char* named;
  };
  const std::size_t broken_bond = static_cast<std::size_t>(
      std::find_if(st.ints("bonds/broken").begin(), st.ints("bonds/broken").end(),
                   [](std::int64_t b) { return b != 0; }) -
      st.ints("bonds/broken").begin());
  ASSERT_LT(broken_bond, st.ints("bonds/broken").size());
  const std::vector<Fault> faults = {
      {"a step more", [](Checkpoint& c) { c.state.integer["run/steps"][0] += 1; }, "run/steps"},
      {"a step less", [](Checkpoint& c) { c.state.integer["run/steps"][0] -= 1; }, "run/steps"},
      {"later", [dt](Checkpoint& c) { c.state.real["run/time"][0] += 3 * dt; }, "run/time"},
      {"negative steps",
       [](Checkpoint& c) {
         c.state.integer["run/steps"][0] = -5;
         c.state.real["run/time"][0] = 0;
       },
       "run/steps"},
      {"a broken bond more", [](Checkpoint& c) { c.state.integer["bonds/broken_count"][0] += 1; },
       "bonds/broken_count"},
      {"a bond healed",
       [broken_bond](Checkpoint& c) { c.state.integer["bonds/broken"][broken_bond] = 0; },
       "bonds/broken_count"},
      {"a break of no kind",
       [broken_bond](Checkpoint& c) { c.state.integer["bonds/broken"][broken_bond] = 7; },
       "bonds/broken"},
      {"more touching contacts than contacts",
       [](Checkpoint& c) {
         c.state.integer["contacts/touching"][0] =
             static_cast<std::int64_t>(c.state.integer["contacts/i"].size()) + 1;
       },
       "contacts/touching"},
      {"more touching wall contacts than wall contacts",
       [](Checkpoint& c) {
         c.state.integer["segments/touching"][0] =
             static_cast<std::int64_t>(c.state.integer["segments/wall"].size()) + 1;
       },
       "segments/touching"},
      {"a contact list flag of 2", [](Checkpoint& c) { c.state.integer["contacts/valid"][0] = 2; },
       "contacts/valid"},
      {"a contact of a disk with itself",
       [](Checkpoint& c) { c.state.integer["contacts/j"][0] = c.state.integer["contacts/i"][0]; },
       "contacts/j"},
      {"a contact fewer in one array",
       [](Checkpoint& c) { c.state.real["contacts/shear"].pop_back(); }, "contacts/shear"},
      {"a disk fewer", [](Checkpoint& c) { c.state.real["disks/ux"].pop_back(); }, "disks/ux"},
      {"build positions of a disk fewer",
       [](Checkpoint& c) {
         c.state.real["contacts/x_built"].pop_back();
         c.state.real["contacts/y_built"].pop_back();
       },
       "contacts/x_built"},
      {"a history row fewer",
       [](Checkpoint& c) {
         auto& h = c.state.real["driver/history"];
         h.resize(h.size() - h.size() / static_cast<std::size_t>(kStep / 10));
       },
       "driver/history"},
      {"another history cadence",
       [](Checkpoint& c) { c.state.integer["driver/history_every"][0] = 7; }, "driver/history"},
      {"a history cadence of 0",
       [](Checkpoint& c) { c.state.integer["driver/history_every"][0] = 0; },
       "driver/history_every"},
      {"a history begun after the step",
       [](Checkpoint& c) { c.state.integer["driver/history_since"][0] = kStep + 1; },
       "driver/history_since"},
      {"an infinite-ratio flag of 2",
       [](Checkpoint& c) { c.state.integer["run/unbalanced_infinite"][0] = 2; },
       "run/unbalanced_infinite"},
      {"another model's case", [](Checkpoint& c) { set_key(c.case_toml, "width", "64"); },
       "the model needs"},
      {"another time step's case", [](Checkpoint& c) { set_key(c.case_toml, "safety", "0.2"); },
       "run/dt"},
  };
  for (const Fault& f : faults) {
    Checkpoint c = intact;
    f.edit(c);
    write(c);
    const std::string why = refusal(work_);
    EXPECT_HAS(why, "refused") << " (" << f.what << ")";
    EXPECT_HAS(why, f.named) << " (" << f.what << ")";
  }
}

TEST_F(CheckpointFaults, NonFiniteStateIsNeitherWrittenNorResumed) {
  Checkpoint c = read_checkpoint(intact_);
  c.state.real["disks/vx"][3] = std::numeric_limits<double>::quiet_NaN();
  fs::create_directories(work_.parent_path());
  try {
    write_checkpoint(work_.parent_path(), c);
    ADD_FAILURE() << "a NaN state was written";
  } catch (const std::exception& e) {
    EXPECT_HAS(std::string(e.what()), "disks/vx");
  }
  EXPECT_FALSE(fs::exists(work_));
  // A forger's file with every checksum matching: the values themselves are refused.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<std::tuple<std::string, std::size_t, double>> faults = {
      {"/real/disks.vx", 3, nan},
      {"/real/run.energies", 0, inf},
      {"/real/contacts.shear", 0, -inf},
      {"/real/driver.history", 5, nan}};
  for (const auto& [path, k, value] : faults) {
    fresh();
    forge(work_, path, set_value(k, value));
    const std::string why = refusal(work_);
    EXPECT_HAS(why, "refused") << path;
    std::string key = path.substr(path.find('/', 1) + 1);
    std::replace(key.begin(), key.end(), '.', '/');
    EXPECT_HAS(why, key);
  }
  // The forger's tool is sound: a value changed within reason passes every checksum and resumes
  // (only its meaning could tell).
  fresh();
  forge(work_, "/real/disks.vx", set_value(3, 1e-9));
  EXPECT_EQ(refusal(work_), "");
}

TEST_F(CheckpointFaults, CheckpointWithoutChecksumsIsRefusedAsAnOlderBdems) {
  // The layout bdem wrote before checksums: the same datasets, contiguous, with no attributes.
  const Checkpoint c = read_checkpoint(intact_);
  fs::create_directories(work_.parent_path());
  const hid_t f = H5Fcreate(work_.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  hdf5::create_group(f, "/real");
  hdf5::create_group(f, "/integer");
  const auto name = [](std::string k) {
    std::replace(k.begin(), k.end(), '/', '.');
    return k;
  };
  for (const auto& [key, v] : c.state.real)
    hdf5::write_dataset(f, "/real/" + name(key), H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {v.size()},
                        v.data());
  for (const auto& [key, v] : c.state.integer)
    hdf5::write_dataset(f, "/integer/" + name(key), H5T_STD_I64LE, H5T_NATIVE_INT64, {v.size()},
                        v.data());
  for (const auto& [path, text] :
       {std::pair{"/case_toml", &c.case_toml}, std::pair{"/case_name", &c.case_name},
        std::pair{"/case_file", &c.case_file}})
    hdf5::write_dataset(f, path, H5T_STD_U8LE, H5T_NATIVE_UCHAR, {text->size()}, text->data());
  H5Fclose(f);
  EXPECT_HAS(refusal(work_), "written by an older bdem without checksums");
}

TEST_F(CheckpointFaults, ResumedWithAnotherHistoryCadenceItsCheckpointsStillResume) {
  // The rows counted from the resumed step on: the next checkpoint's history checks out.
  const Checkpoint cp = read_checkpoint(intact_);
  ExplicitRunOptions o;
  o.out_dir = work_.parent_path().string();
  o.resume = &cp;
  o.history_every = 7;
  o.checkpoint_every = 1000;
  o.stop_after = kStep + 1000;
  run_cutting_case(parse_case(cp.case_toml, "cut.toml"), o);
  ASSERT_EQ(read_checkpoint(work_).state.count("run/steps"), kStep + 1000);
  EXPECT_EQ(refusal(work_), "");
}

TEST_F(CheckpointFaults, BdemResumeOfADamagedCheckpointExits2NamingTheDataset) {
  const auto extents = data_extents(intact_, "/real/disks.ux");
  ASSERT_FALSE(extents.empty());
  fresh();
  flip_byte(work_, extents[0].first + 17, 0x10);
  const CliRun r = bdem_cli("resume " + work_.parent_path().string() + " --quiet");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_HAS(r.output, "cannot resume from " + work_.string());
  EXPECT_HAS(r.output, "/real/disks.ux");
  EXPECT_FALSE(fs::exists(work_.parent_path() / "summary.json"));

  Checkpoint c = read_checkpoint(intact_);
  c.state.integer["run/steps"][0] += 1;
  write(c);
  const CliRun s = bdem_cli("resume " + work_.parent_path().string() + " --quiet");
  EXPECT_EQ(s.status, 2) << s.output;
  EXPECT_HAS(s.output, "run/steps");
}

TEST_F(CheckpointFaults, BdemResumeChecksItsOptionsAsExplicitDoes) {
  fresh();
  for (const char* bad :
       {"--history-every 0", "--history-every -1", "--checkpoint-every 0", "--every -1"}) {
    const CliRun r = bdem_cli("resume " + work_.parent_path().string() + " --quiet " + bad);
    EXPECT_EQ(r.status, 2) << bad << ": " << r.output;
    const std::string option(bad, std::string(bad).find(' '));
    EXPECT_HAS(r.output, option);
  }
  // The cadences a checkpoint brings are checked as the options are.
  for (const char* key : {"driver/every", "driver/checkpoint_every"}) {
    Checkpoint c = read_checkpoint(intact_);
    c.state.integer[key][0] = -3;
    write(c);
    const CliRun r = bdem_cli("resume " + work_.parent_path().string() + " --quiet");
    EXPECT_EQ(r.status, 2) << key << ": " << r.output;
    EXPECT_HAS(r.output, key);
  }
}
