// Fault injection on the real bdem binary (ctest label `faults`): a disk that fails at every one
// of a run's writes in turn (fault_shim.c, preloaded), and kill -TERM / -KILL at random points of
// a run. Each time the folder's earlier results must stay byte for byte as they were, the message
// must name the OS reason, and no temporary may outlive the next run.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "io/OutputSet.hpp"

extern char** environ;

namespace fs = std::filesystem;

namespace {

struct Outcome {
  int status = -1; ///< the exit status, or -1 when a signal ended it
  int signal = 0;
  std::string output;
};

std::string slurp(const fs::path& f) {
  std::ifstream in(f, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Starts bdem with `args` and `env` added to the environment; stdout and stderr go to `log`.
pid_t start(const std::vector<std::string>& args, const std::map<std::string, std::string>& env,
            const fs::path& log) {
  std::vector<std::string> envs;
  for (char** e = environ; *e; ++e) {
    const std::string kv = *e;
    if (!env.count(kv.substr(0, kv.find('=')))) envs.push_back(kv);
  }
  for (const auto& [k, v] : env)
    envs.push_back(k + "=" + v);
  std::vector<std::string> argv = {BDEM_EXE};
  argv.insert(argv.end(), args.begin(), args.end());
  std::vector<char*> a, e;
  for (auto& s : argv)
    a.push_back(s.data());
  a.push_back(nullptr);
  for (auto& s : envs)
    e.push_back(s.data());
  e.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, BDEM_EXE, &fa, nullptr, a.data(), e.data());
  posix_spawn_file_actions_destroy(&fa);
  return rc == 0 ? pid : -1;
}

Outcome finish(pid_t pid, const fs::path& log) {
  Outcome r;
  int st = 0;
  if (pid < 0 || waitpid(pid, &st, 0) != pid) return r;
  if (WIFEXITED(st)) r.status = WEXITSTATUS(st);
  if (WIFSIGNALED(st)) r.signal = WTERMSIG(st);
  r.output = slurp(log);
  return r;
}

/// Every regular file under `dir`, by relative path, with its bytes.
std::map<std::string, std::string> snapshot(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) files[fs::relative(e.path(), dir).string()] = slurp(e.path());
  return files;
}

/// The temporaries, backups and commit journals under `dir` (hidden names ending in
/// .tmp-<pid> or .old-<pid>).
std::vector<std::string> leftovers(const fs::path& dir) {
  std::vector<std::string> found;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (name[0] == '.' &&
        (name.find(".tmp-") != std::string::npos || name.find(".old-") != std::string::npos))
      found.push_back(fs::relative(e.path(), dir).string());
  }
  return found;
}

/// Whether one of bdem's error lines ("bdem: ...") gives `reason`.
bool error_names(const std::string& output, const std::string& reason) {
  std::istringstream in(output);
  for (std::string line; std::getline(in, line);)
    if (line.rfind("bdem: ", 0) == 0 && line.find(reason) != std::string::npos) return true;
  return false;
}

std::vector<std::string> names(const std::map<std::string, std::string>& files) {
  std::vector<std::string> n;
  for (const auto& [name, bytes] : files)
    n.push_back(name);
  return n;
}

// The environment every child gets: AddressSanitizer (debug preset) wants its runtime first in
// the library list, which a preloaded shim cannot be; the shim does not need it to be.
std::map<std::string, std::string> base_env() {
  const char* asan = std::getenv("ASAN_OPTIONS");
  return {{"ASAN_OPTIONS", std::string(asan ? asan : "") + ":verify_asan_link_order=0"}};
}

/// Memory-backed when the machine has one (/dev/shm): the hundreds of runs' fsyncs then cost
/// nothing, and the calls that fail are the same.
fs::path scratch_root() {
  std::error_code ec;
  if (fs::is_directory("/dev/shm", ec) && ::access("/dev/shm", W_OK) == 0) return "/dev/shm";
  return fs::temp_directory_path();
}

class Faults : public testing::Test {
protected:
  fs::path root_ = scratch_root() / ("bdem_faults_" + std::to_string(::getpid()));
  void SetUp() override {
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(root_);
  }

  Outcome bdem(const std::vector<std::string>& args, std::map<std::string, std::string> env = {}) {
    for (const auto& [k, v] : base_env())
      env.emplace(k, v);
    const fs::path log = root_ / "log.txt";
    return finish(start(args, env, log), log);
  }

  /// The model's command into `out` (appended --out).
  std::vector<std::string> with_out(std::vector<std::string> cmd, const fs::path& out) {
    cmd.push_back("--out");
    cmd.push_back(out.string());
    return cmd;
  }

  // `first` into a folder, then `second` (another answer) with the disk failing at each of its
  // watched calls in turn: every failure must leave the first run's files as they were. A few
  // runs go at once, each into its own copy of the folder (most of a run is bdem's start-up).
  //
  // With `stride` > 1 only every stride-th call fails, and every one of the last `tail` (the
  // commit: syncs, backups, journal, renames), to keep the long runs' sweeps short.
  void sweep_disk_faults(const std::vector<std::string>& first,
                         const std::vector<std::string>& second, long stride = 1, long tail = 0) {
    const fs::path seed_dir = root_ / "seed";
    const Outcome seed = bdem(with_out(first, seed_dir));
    ASSERT_EQ(seed.status, 0) << seed.output;
    const auto before = snapshot(seed_dir);
    const auto copy_of_seed = [&](const fs::path& dir) {
      fs::remove_all(dir);
      fs::copy(seed_dir, dir, fs::copy_options::recursive);
    };
    // How many watched calls the second run makes into a folder like this one.
    const fs::path counted = root_ / "counted";
    copy_of_seed(counted);
    const Outcome count =
        bdem(with_out(second, counted), {{"LD_PRELOAD", FAULT_SHIM},
                                         {"BDEM_FAULT_DIR", counted.string()},
                                         {"BDEM_FAULT_COUNT", (root_ / "count").string()}});
    ASSERT_EQ(count.status, 0) << count.output;
    const long calls = std::stol(slurp(root_ / "count"));
    ASSERT_GT(calls, 10) << "the shim watched no writes: is it preloaded?";
    const auto fresh = snapshot(counted); // what the second run writes when nothing fails
    ASSERT_NE(fresh.at("summary.json"), before.at("summary.json"));

    constexpr int slots = 3;
    std::vector<fs::path> dirs;
    for (int j = 0; j < slots; ++j) {
      std::string name = std::to_string(j); // built piecewise: GCC 12 warns falsely (-Wrestrict)
      name.insert(0, 1, 'o');               // on "o" + std::string at -O3
      dirs.push_back(root_ / name);
      copy_of_seed(dirs.back());
    }
    std::vector<long> failing;
    for (long k = 1; k <= calls; ++k)
      if ((k - 1) % stride == 0 || k > calls - tail) failing.push_back(k);
    int recovered = 0;
    for (std::size_t i0 = 0; i0 < failing.size(); i0 += slots) {
      std::vector<std::pair<long, pid_t>> running;
      for (std::size_t i = i0; i < i0 + slots && i < failing.size(); ++i) {
        const long k = failing[i];
        const fs::path& dir = dirs[i - i0];
        std::map<std::string, std::string> env = base_env();
        env.insert({{"LD_PRELOAD", FAULT_SHIM},
                    {"BDEM_FAULT_DIR", dir.string()},
                    {"BDEM_FAULT_AT", std::to_string(k)},
                    {"BDEM_FAULT_ERRNO", k % 2 ? "ENOSPC" : "EIO"}});
        running.emplace_back(k, start(with_out(second, dir), env, dir.string() + ".log"));
      }
      for (std::size_t i = 0; i < running.size(); ++i) {
        const auto [k, pid] = running[i];
        const fs::path& dir = dirs[i];
        const Outcome r = finish(pid, dir.string() + ".log");
        recovered += check_faulted_run(k, calls, r, dir, before, fresh);
        if (r.status == 0) copy_of_seed(dir);
      }
    }
    EXPECT_LE(recovered, 4);
    // And the run without faults goes through.
    const Outcome last = bdem(with_out(second, dirs[0]));
    EXPECT_EQ(last.status, 0) << last.output;
    EXPECT_EQ(leftovers(dirs[0]), std::vector<std::string>{});
  }

  /// Checks the run that had call k fail; true when it recovered (exit 0).
  bool check_faulted_run(long k, long calls, const Outcome& r, const fs::path& dir,
                         const std::map<std::string, std::string>& before,
                         const std::map<std::string, std::string>& fresh) {
    SCOPED_TRACE("call " + std::to_string(k) + " of " + std::to_string(calls) + ":\n" + r.output);
    EXPECT_NE(r.output.find("fault_shim: call " + std::to_string(k) + " "), std::string::npos)
        << "the fault was not injected";
    EXPECT_EQ(leftovers(dir), std::vector<std::string>{});
    const auto now = snapshot(dir);
    if (r.status == 0) {
      // Only a failed open that HDF5 retries itself (H5Fcreate's probe) may go unnoticed, and
      // then the run's files are all there, complete (HDF5 stamps times: sizes are compared).
      EXPECT_NE(r.output.find("(open "), std::string::npos);
      EXPECT_EQ(names(now), names(fresh));
      for (const auto& [name, bytes] : fresh) {
        const bool summary = fs::path(name).filename() == "summary.json"; // it has the seconds
        if (!summary && now.count(name)) {
          EXPECT_EQ(now.at(name).size(), bytes.size()) << name;
        }
      }
      return true;
    }
    const std::string reason = std::strerror(k % 2 ? ENOSPC : EIO);
    EXPECT_GT(r.status, 0) << "ended by signal " << r.signal;
    EXPECT_TRUE(error_names(r.output, reason)) << "no error naming the OS reason";
    EXPECT_EQ(names(now), names(before));
    for (const auto& [name, bytes] : before)
      EXPECT_TRUE(now.count(name) && now.at(name) == bytes) << name << " changed";
    return false;
  }
};

// Under the sanitizers every run starts several times slower: the long sweeps take every few calls.
#ifdef BDEM_SANITIZED
constexpr bool sanitized = true;
#else
constexpr bool sanitized = false;
#endif

const std::string ucs = std::string(BDEM_SOURCE_DIR) + "/cases/ucs_t20.toml";

TEST_F(Faults, StaticRunKeepsTheEarlierResultsAtEveryFailedWrite) {
  sweep_disk_faults({"static", ucs, "--set", "packing.N=6"},
                    {"static", ucs, "--set", "packing.N=6", "--set", "test.displacement=0.02"});
}

TEST_F(Faults, ExplicitRunKeepsTheEarlierResultsAtEveryFailedWrite) {
  sweep_disk_faults(
      {"explicit", ucs, "--set", "packing.N=6", "--quiet"},
      {"explicit", ucs, "--set", "packing.N=6", "--set", "test.displacement=0.02", "--quiet"},
      sanitized ? 3 : 1, 20);
}

TEST_F(Faults, StrengthRunKeepsTheEarlierResultsAtEveryFailedWrite) {
  const std::vector<std::string> pair = {"strength",    ucs,      "--set",
                                         "packing.N=6", "--set",  "bonds.tensile_strength=2e5",
                                         "--no-plot",   "--quiet"};
  std::vector<std::string> other = pair;
  other.insert(other.end(), {"--set", "test.velocity=0.002"});
  // Its two runs write like the explicit run above; every call of its commit fails in turn.
  sweep_disk_faults(pair, other, sanitized ? 12 : 5, 40);
}

// kill -TERM and kill -KILL at random moments of a run (a fixed seed) into a folder holding an
// earlier result: the result stays; the temporaries a kill -9 leaves go at the next run, but a
// running process's temporaries are left alone.
TEST_F(Faults, KilledRunsKeepTheEarlierResultsAndTheNextRunCleansUp) {
  const fs::path out = root_ / "o";
  const std::vector<std::string> run = {"explicit", ucs,  "--set",  "packing.N=14",
                                        "--every",  "20", "--quiet"};
  std::vector<std::string> other = run;
  other.insert(other.end(), {"--set", "test.displacement=0.02"});
  const auto t0 = std::chrono::steady_clock::now();
  const Outcome seed = bdem(with_out(run, out));
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_EQ(seed.status, 0) << seed.output;
  // A temporary of this (running) process must survive every run below.
  const fs::path live = out / (".result.h5.tmp-" + std::to_string(::getpid()));
  std::ofstream(live) << "a concurrent run's";

  std::mt19937 rng(20240616);
  std::uniform_real_distribution<double> when(0.0, seconds);
  int killed = 0, left_temporaries = 0;
  for (int k = 0; k < 8; ++k) {
    const int sig = k % 2 ? SIGKILL : SIGTERM;
    const auto before = snapshot(out);
    const double delay = when(rng);
    std::map<std::string, std::string> env = base_env();
    const fs::path log = root_ / "killed.txt";
    const pid_t pid = start(with_out(other, out), env, log);
    ASSERT_GT(pid, 0);
    // Half the kills count from the start (bdem's start-up included), half from the moment the run
    // has begun writing its result, whenever a loaded machine gets it there.
    if (k % 4 >= 2) {
      const fs::path tmp = out / (".result.h5.tmp-" + std::to_string(pid));
      const auto t = std::chrono::steady_clock::now();
      while (!fs::exists(tmp) && std::chrono::steady_clock::now() - t < std::chrono::seconds(20))
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    std::this_thread::sleep_for(std::chrono::duration<double>(k % 4 >= 2 ? delay / 4 : delay));
    ::kill(pid, sig);
    const Outcome r = finish(pid, log);
    SCOPED_TRACE("signal " + std::to_string(sig) + " after " + std::to_string(delay) + " s");
    if (r.signal == 0) continue; // it had ended: its results are the earlier ones from now on
    ++killed;
    const auto now = snapshot(out);
    std::size_t changed = 0;
    for (const auto& [name, bytes] : before) {
      ASSERT_TRUE(now.count(name)) << name << " is gone";
      if (name.front() == '.') continue; // the live temporary, below
      changed += !(now.at(name) == bytes);
    }
    // All or nothing. Results that changed mean the commit had begun. Without its journal it had
    // passed its commit point (the journal's removal; a TERM is held until then): every staged
    // file is in place, none is left staged (files whose bytes the two runs share read as
    // unchanged, so they are not counted). With the journal, only a kill -9 can have stopped it
    // in its renames (a loaded machine widens that window), and the next run into the folder
    // rolls them back, to the earlier files byte for byte.
    const fs::path journal = out / (".bdem-commit.tmp-" + std::to_string(pid));
    if (changed > 0 && !fs::exists(journal)) {
      for (const auto& [name, bytes] : before) {
        if (name.front() == '.') continue;
        EXPECT_FALSE(fs::exists(out / ("." + name + ".tmp-" + std::to_string(pid))))
            << name << " still staged, yet results changed without a commit under way";
      }
    } else if (changed > 0) {
      EXPECT_EQ(sig, SIGKILL) << "a TERM stopped a commit in its renames";
      bdem::remove_stale_temporaries(out);
      const auto back = snapshot(out);
      for (const auto& [name, bytes] : before) {
        if (name.front() == '.') continue;
        EXPECT_TRUE(back.count(name) && back.at(name) == bytes) << name << " not rolled back";
      }
    }
    left_temporaries += leftovers(out).size() > 1;
    // The next run into the folder removes what the killed one left.
    const Outcome next = bdem(with_out(run, out));
    ASSERT_EQ(next.status, 0) << next.output;
    EXPECT_EQ(leftovers(out), std::vector<std::string>{live.filename().string()});
  }
  EXPECT_GE(killed, 4);
  EXPECT_GE(left_temporaries, 1) << "no kill found a run writing: the test missed its point";
  EXPECT_TRUE(fs::exists(live));
}

} // namespace
