#include "io/History.hpp"

#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <unistd.h>

#include "io/ResultWriter.hpp"

namespace bdem {

HistoryCsv::HistoryCsv(const std::string& path, const std::vector<std::string>& columns)
    : path_(path), columns_(columns.size()) {
  const std::filesystem::path p(path);
  std::error_code ec;
  if (p.has_parent_path()) std::filesystem::create_directories(p.parent_path(), ec);
  std::string name = p.filename().string();
  name.insert(0, 1, '.');
  name += ".tmp-" + std::to_string(::getpid());
  tmp_ = (p.parent_path() / name).string();
  out_.open(tmp_);
  if (!out_) throw std::runtime_error(path + ": cannot write (temporary " + tmp_ + ")");
  for (std::size_t k = 0; k < columns.size(); ++k)
    out_ << (k ? "," : "") << columns[k];
  out_ << "\n";
}

HistoryCsv::~HistoryCsv() {
  if (!done_) {
    out_.close();
    std::error_code ec;
    std::filesystem::remove(tmp_, ec);
  }
}

void HistoryCsv::row(const std::vector<double>& values) {
  if (values.size() != columns_) throw std::logic_error("HistoryCsv: wrong number of values");
  char buf[32];
  for (std::size_t k = 0; k < values.size(); ++k) {
    std::snprintf(buf, sizeof buf, "%.10g", values[k]);
    out_ << (k ? "," : "") << buf;
  }
  out_ << "\n";
}

void HistoryCsv::finish() {
  out_.close();
  if (!out_) throw std::runtime_error(path_ + ": write failed");
  commit_file(tmp_, path_);
  done_ = true;
}

} // namespace bdem
