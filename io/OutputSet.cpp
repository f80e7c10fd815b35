#include "io/OutputSet.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <fstream>
#include <optional>
#include <set>
#include <stdexcept>
#include <system_error>

#include "io/Summary.hpp"

namespace bdem {

namespace fs = std::filesystem;

namespace {

std::runtime_error os_error(const std::string& what, int err) {
  return std::runtime_error(what + ": " + std::strerror(err));
}

/// Built piecewise: GCC 12 warns falsely (-Wrestrict) on "." + std::string at -O3.
std::string hidden(const std::string& name, const char* kind, long long pid) {
  std::string s = name;
  s.insert(0, 1, '.');
  s += kind;
  s += std::to_string(pid);
  return s;
}

fs::path backup_name(const fs::path& final_path, long long pid) {
  return final_path.parent_path() / hidden(final_path.filename().string(), ".old-", pid);
}

const std::string journal_prefix = ".bdem-commit.tmp-";

/// The pid at the end of a temporary's or backup's name (.NAME.tmp-<pid>, .NAME.old-<pid>).
std::optional<long long> owner_pid(const std::string& name) {
  if (name.size() < 2 || name[0] != '.') return std::nullopt;
  const auto dash = name.rfind('-');
  if (dash == std::string::npos || dash + 1 == name.size() || dash < 4) return std::nullopt;
  const std::string kind = name.substr(dash - 4, 5);
  if (kind != ".tmp-" && kind != ".old-") return std::nullopt;
  long long pid = 0;
  for (std::size_t k = dash + 1; k < name.size(); ++k) {
    if (name[k] < '0' || name[k] > '9' || pid > (1LL << 40)) return std::nullopt;
    pid = 10 * pid + (name[k] - '0');
  }
  return pid;
}

bool running(long long pid) {
  if (pid <= 0 || pid > 0x7fffffffLL) return false;
  return ::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM;
}

/// A journal left by a commit that never finished: put back each file it replaced (from its
/// backup) and remove each it added.
void roll_back(const fs::path& journal, long long pid) {
  const fs::path dir = journal.parent_path();
  std::ifstream in(journal);
  std::string line;
  std::error_code ignored;
  while (std::getline(in, line)) {
    if (line.size() < 3 || line[1] != ' ') continue;
    const fs::path final_path = dir / line.substr(2);
    if (line[0] == 'b') {
      if (fs::exists(backup_name(final_path, pid), ignored))
        fs::rename(backup_name(final_path, pid), final_path, ignored);
    } else if (line[0] == 'n') {
      fs::remove(final_path, ignored);
    }
  }
  fs::remove(journal, ignored);
}

void clean(const fs::path& dir, int depth) {
  std::error_code ec;
  std::vector<fs::path> entries;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec))
    entries.push_back(it->path());
  // Journals first: rolling back needs the backups the second pass removes.
  for (const fs::path& p : entries) {
    const std::string name = p.filename().string();
    if (name.rfind(journal_prefix, 0) != 0) continue;
    if (const auto pid = owner_pid(name); pid && !running(*pid)) roll_back(p, *pid);
  }
  for (const fs::path& p : entries) {
    const std::string name = p.filename().string();
    if (const auto pid = owner_pid(name); pid && !running(*pid)) {
      if (fs::is_regular_file(fs::symlink_status(p, ec))) fs::remove(p, ec);
    } else if (depth > 0 && fs::is_directory(fs::symlink_status(p, ec))) {
      clean(p, depth - 1);
    }
  }
}

// A signal that would end the process while the set's files are being renamed waits until the
// renames are done or undone, so the folder never holds half of one run and half of another. (A
// kill -9 cannot wait: the journal undoes that one at the next run.)
volatile std::sig_atomic_t pending_signal = 0;
extern "C" void defer_signal(int s) {
  pending_signal = s;
}

class DeferSignals {
public:
  DeferSignals() {
    pending_signal = 0;
    struct sigaction act {};
    act.sa_handler = defer_signal;
    sigemptyset(&act.sa_mask);
    for (std::size_t k = 0; k < signals.size(); ++k)
      sigaction(signals[k], &act, &old_[k]);
  }
  DeferSignals(const DeferSignals&) = delete;
  DeferSignals& operator=(const DeferSignals&) = delete;
  ~DeferSignals() {
    for (std::size_t k = 0; k < signals.size(); ++k)
      sigaction(signals[k], &old_[k], nullptr);
    if (pending_signal != 0) std::raise(pending_signal);
  }

private:
  static constexpr std::array<int, 4> signals = {SIGINT, SIGTERM, SIGHUP, SIGQUIT};
  std::array<struct sigaction, 4> old_{};
};

/// A second name for the file at `from`, so it can be put back if the commit fails.
void keep(const fs::path& from, const fs::path& backup) {
  if (::link(from.c_str(), backup.c_str()) == 0) return;
  const int err = errno;
  // File systems without hard links get a copy.
  if (err == EPERM || err == EOPNOTSUPP || err == EMLINK) {
    std::error_code ec;
    if (fs::copy_file(from, backup, fs::copy_options::overwrite_existing, ec)) return;
    throw std::runtime_error("cannot keep a copy of " + from.string() +
                             " while replacing it: " + ec.message());
  }
  throw os_error("cannot keep " + from.string() + " while replacing it (link to " +
                     backup.string() + ")",
                 err);
}

} // namespace

// --- OutputFile ----------------------------------------------------------------------------------

OutputFile::OutputFile(fs::path path) : path_(std::move(path)) {
  fd_ = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd_ < 0) throw os_error("cannot create " + path_.string(), errno);
}

OutputFile::~OutputFile() {
  if (fd_ >= 0) ::close(fd_);
}

void OutputFile::write(std::string_view text) {
  if (fd_ < 0) throw std::logic_error("cannot write " + path_.string() + ": it is closed");
  buffer_.append(text);
  if (buffer_.size() >= (1u << 16)) flush();
}

void OutputFile::flush() {
  std::size_t done = 0;
  while (done < buffer_.size()) {
    const ssize_t n = ::write(fd_, buffer_.data() + done, buffer_.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw os_error("cannot write " + path_.string(), errno);
    done += static_cast<std::size_t>(n);
  }
  buffer_.clear();
}

void OutputFile::close() {
  flush();
  const int fd = std::exchange(fd_, -1);
  // Some file systems (NFS) report a failed write only here.
  if (::close(fd) != 0) throw os_error("cannot close " + path_.string(), errno);
}

void sync_path(const fs::path& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw os_error("cannot open " + path.string() + " to sync it", errno);
  const int rc = ::fsync(fd);
  const int err = errno;
  ::close(fd);
  if (rc != 0) throw os_error("cannot sync " + path.string(), err);
}

fs::path temp_name(const fs::path& folder, const std::string& name, long long pid) {
  return folder / hidden(name, ".tmp-", pid);
}

void remove_stale_temporaries(const fs::path& folder) {
  clean(folder, 2);
}

// --- OutputSet -----------------------------------------------------------------------------------

OutputSet::OutputSet(fs::path folder)
    : folder_(folder.empty() ? fs::path(".") : std::move(folder)), writes_(writes_files()),
      pid_(::getpid()) {
  if (!writes_) return;
  std::error_code ec;
  fs::create_directories(folder_, ec);
  if (ec || !fs::is_directory(folder_))
    throw std::runtime_error("cannot create output folder " + folder_.string() + ": " +
                             (ec ? ec.message() : "not a directory"));
  remove_stale_temporaries(folder_);
}

OutputSet::~OutputSet() {
  std::error_code ignored;
  for (const auto& [name, tmp] : staged_)
    fs::remove(tmp, ignored);
}

fs::path OutputSet::stage(const std::string& name) {
  const fs::path rel(name);
  if (name.empty() || rel.is_absolute() || rel.filename().empty() ||
      std::find(rel.begin(), rel.end(), "..") != rel.end())
    throw std::logic_error("output name '" + name + "' is not a file name inside the folder");
  for (const auto& staged : staged_)
    if (staged.first == name) throw std::logic_error("output " + name + " is staged twice");
  const fs::path final_path = folder_ / rel;
  const fs::path tmp = temp_name(final_path.parent_path(), rel.filename().string(), pid_);
  if (writes_) {
    std::error_code ec;
    fs::create_directories(final_path.parent_path(), ec);
    if (ec)
      throw std::runtime_error("cannot create folder " + final_path.parent_path().string() + ": " +
                               ec.message());
    staged_.emplace_back(name, tmp);
  }
  return tmp;
}

void OutputSet::write_text(const std::string& name, const std::string& text) {
  const fs::path tmp = stage(name);
  if (!writes_) return;
  OutputFile f(tmp);
  f.write(text);
  f.close();
}

void OutputSet::write_json(const std::string& name, const nlohmann::json& j) {
  write_text(name, j.dump(2) + "\n");
}

void OutputSet::commit() {
  commit_into(folder_);
  std::error_code ignored;
  if (writes_) fs::remove_all(folder_ / "partial", ignored);
}

void OutputSet::commit_partial() {
  std::error_code ignored;
  if (writes_) fs::remove_all(folder_ / "partial", ignored);
  commit_into(folder_ / "partial");
}

void OutputSet::commit_into(const fs::path& dest) {
  if (!writes_) return;
  const DeferSignals defer;
  for (const auto& [name, tmp] : staged_)
    sync_path(tmp);

  struct Entry {
    fs::path tmp, final_path, backup;
    bool had_old = false, moved = false;
  };
  std::vector<Entry> entries;
  std::set<fs::path> dirs;
  for (const auto& [name, tmp] : staged_) {
    Entry e{tmp, dest / name, backup_name(dest / name, pid_)};
    std::error_code ec;
    fs::create_directories(e.final_path.parent_path(), ec);
    if (ec)
      throw std::runtime_error("cannot create folder " + e.final_path.parent_path().string() +
                               ": " + ec.message());
    dirs.insert(e.final_path.parent_path());
    entries.push_back(std::move(e));
  }
  const fs::path journal = temp_name(folder_, "bdem-commit", pid_);
  std::error_code ignored;
  try {
    std::string lines;
    for (Entry& e : entries) {
      // A folder under the final name is no earlier result: the rename below refuses it.
      const fs::file_status st = fs::symlink_status(e.final_path, ignored);
      e.had_old = fs::exists(st) && !fs::is_directory(st);
      if (e.had_old) keep(e.final_path, e.backup);
      lines += (e.had_old ? "b " : "n ") + e.final_path.lexically_relative(folder_).string() + "\n";
    }
    OutputFile j(journal);
    j.write(lines);
    j.close();
    sync_path(journal);
    for (Entry& e : entries) {
      if (::rename(e.tmp.c_str(), e.final_path.c_str()) != 0)
        throw os_error("cannot move " + e.tmp.string() + " to " + e.final_path.string(), errno);
      e.moved = true;
    }
    // The renames themselves reach the disk only with their folders.
    for (const fs::path& d : dirs)
      sync_path(d);
  } catch (...) {
    for (Entry& e : entries) {
      if (e.moved && e.had_old)
        fs::rename(e.backup, e.final_path, ignored);
      else if (e.moved)
        fs::remove(e.final_path, ignored);
      else if (e.had_old)
        fs::remove(e.backup, ignored);
    }
    fs::remove(journal, ignored);
    throw;
  }
  fs::remove(journal, ignored); // the commit point: from here on the new files stay
  for (const Entry& e : entries)
    if (e.had_old) fs::remove(e.backup, ignored);
  staged_.clear();
}

} // namespace bdem
