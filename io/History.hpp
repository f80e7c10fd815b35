#pragma once
// A CSV time history written under a temporary name and renamed into place by finish(), so a run
// that fails keeps the previous history.csv.
#include <fstream>
#include <string>
#include <vector>

namespace bdem {

class HistoryCsv {
public:
  HistoryCsv(const std::string& path, const std::vector<std::string>& columns);
  ~HistoryCsv(); ///< removes the temporary unless finish() succeeded
  HistoryCsv(const HistoryCsv&) = delete;
  HistoryCsv& operator=(const HistoryCsv&) = delete;

  void row(const std::vector<double>& values);
  void finish();

private:
  std::string path_, tmp_;
  std::ofstream out_;
  std::size_t columns_;
  bool done_ = false;
};

} // namespace bdem
