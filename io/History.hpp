#pragma once
// A CSV table (a time history, fragments, a profile) staged in the run's OutputSet: written to a
// temporary as the run goes and renamed into place with the run's other outputs, so a run that
// fails keeps the previous table.
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace bdem {

class OutputFile;
class OutputSet;

class HistoryCsv {
public:
  /// A table of its own at `path`, renamed into place by finish().
  HistoryCsv(const std::string& path, const std::vector<std::string>& columns);
  /// Output `name` of `set`, committed by the set's owner.
  HistoryCsv(OutputSet& set, const std::string& name, const std::vector<std::string>& columns);
  ~HistoryCsv(); ///< a table of its own removes its temporary unless finish() succeeded
  HistoryCsv(const HistoryCsv&) = delete;
  HistoryCsv& operator=(const HistoryCsv&) = delete;

  void row(const std::vector<double>& values);
  /// Writes out what is buffered and closes the file (a table of its own is then renamed);
  /// throws with the OS reason.
  void finish();

private:
  void open(OutputSet& set, const std::string& name, const std::vector<std::string>& columns);
  std::unique_ptr<OutputSet> own_;
  std::unique_ptr<OutputFile> out_; ///< null on an MPI rank that writes no files
  std::size_t columns_;
};

} // namespace bdem
