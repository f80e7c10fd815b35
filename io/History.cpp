#include "io/History.hpp"

#include <cstdio>
#include <stdexcept>

#include "io/OutputSet.hpp"

namespace bdem {

HistoryCsv::HistoryCsv(const std::string& path, const std::vector<std::string>& columns)
    : columns_(columns.size()) {
  const std::filesystem::path p(path);
  own_ = std::make_unique<OutputSet>(p.parent_path());
  open(*own_, p.filename().string(), columns);
}

HistoryCsv::HistoryCsv(OutputSet& set, const std::string& name,
                       const std::vector<std::string>& columns)
    : columns_(columns.size()) {
  open(set, name, columns);
}

void HistoryCsv::open(OutputSet& set, const std::string& name,
                      const std::vector<std::string>& columns) {
  const std::filesystem::path tmp = set.stage(name);
  if (!set.writes()) return;
  out_ = std::make_unique<OutputFile>(tmp);
  std::string head;
  for (std::size_t k = 0; k < columns.size(); ++k)
    head += (k ? "," : "") + columns[k];
  out_->write(head + "\n");
}

HistoryCsv::~HistoryCsv() = default;

void HistoryCsv::row(const std::vector<double>& values) {
  if (values.size() != columns_) throw std::logic_error("HistoryCsv: wrong number of values");
  if (!out_) return;
  char buf[32];
  std::string line;
  for (std::size_t k = 0; k < values.size(); ++k) {
    std::snprintf(buf, sizeof buf, "%.10g", values[k]);
    if (k) line += ',';
    line += buf;
  }
  line += '\n';
  out_->write(line);
}

void HistoryCsv::finish() {
  if (out_) out_->close();
  if (own_) own_->commit();
}

} // namespace bdem
