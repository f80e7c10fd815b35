#pragma once
// The files one run writes into its output folder, all or nothing. Every writer stages its file as
// a temporary in the folder (FOLDER/.NAME.tmp-<pid>); the run commits the whole set at its end,
// into FOLDER when it succeeded or into FOLDER/partial when it ended without a checked answer
// (an explicit run stopped by explicit.max_steps, a cross-check that disagrees). Until then the
// folder's earlier results stay as they were, whatever stops the run: an exception, a full disk, a
// signal. The commit itself is journalled, so even a kill -9 in the middle of its renames is
// undone by the next run into the folder (remove_stale_temporaries).
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace bdem {

/// A file written with POSIX calls, so that every failure names the OS reason (strerror):
/// "cannot write FILE: No space left on device". Buffered; close() must be called for the data to
/// count as written (the destructor closes quietly, for the paths that failed anyway).
class OutputFile {
public:
  /// Creates or truncates `path`.
  explicit OutputFile(std::filesystem::path path);
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;
  ~OutputFile();

  void write(std::string_view text);
  /// Writes what is buffered and closes the file; throws naming the file and the OS reason.
  void close();
  const std::filesystem::path& path() const { return path_; }

private:
  void flush();
  std::filesystem::path path_;
  int fd_ = -1;
  std::string buffer_;
};

/// Syncs a written file to disk (fsync), so a rename cannot publish blocks that never got there;
/// throws naming the file and the OS reason.
void sync_path(const std::filesystem::path& path);

/// FOLDER/.NAME.tmp-<pid>.
std::filesystem::path temp_name(const std::filesystem::path& folder, const std::string& name,
                                long long pid);

/// Cleans what runs that no longer exist left in `folder` and the two levels of folders below it:
/// an interrupted commit is rolled back first (its journal), then their temporaries and backups go.
/// Those of a process still running (a concurrent run into the same folder) are left alone.
void remove_stale_temporaries(const std::filesystem::path& folder);

class OutputSet {
public:
  /// The output folder of one run: creates it and cleans the temporaries of killed runs. On an MPI
  /// rank that writes no files (writes_files() false) the set is inert.
  explicit OutputSet(std::filesystem::path folder);
  ~OutputSet(); ///< removes every staged temporary unless the set was committed
  OutputSet(const OutputSet&) = delete;
  OutputSet& operator=(const OutputSet&) = delete;

  const std::filesystem::path& folder() const { return folder_; }
  bool writes() const { return writes_; }

  /// The temporary the writer of output `name` (a path relative to the folder: "result.h5",
  /// "ucs_failure/history.csv") writes; its folder is created. The set owns the file from now on.
  std::filesystem::path stage(const std::string& name);
  /// Stages `name` with this text (JSON: two-space indented, a final newline).
  void write_text(const std::string& name, const std::string& text);
  void write_json(const std::string& name, const nlohmann::json& j);

  /// Syncs every staged file and renames them all to their names in the folder, then removes the
  /// folder's partial/ (what an earlier failed run left). Any failure puts back what was there
  /// before and throws naming the file and the OS reason.
  void commit();
  /// The same into FOLDER/partial (replacing what was there): the output of a run that failed.
  void commit_partial();

private:
  void commit_into(const std::filesystem::path& dest);
  std::filesystem::path folder_;
  bool writes_ = true;
  long long pid_ = 0;
  std::vector<std::pair<std::string, std::filesystem::path>> staged_; ///< name, temporary
};

} // namespace bdem
