#include "io/Summary.hpp"

#include <filesystem>
#include <stdexcept>
#include <unistd.h>

#include "io/OutputSet.hpp"
#include "io/ResultWriter.hpp"

namespace bdem {
namespace {
bool files_on = true;
}

void set_writes_files(bool on) {
  files_on = on;
}
bool writes_files() {
  return files_on;
}

void write_json_atomic(const std::string& path, const nlohmann::json& j) {
  write_text_atomic(path, j.dump(2) + "\n");
}

void write_text_atomic(const std::string& path, const std::string& text) {
  if (!writes_files()) return;
  const std::filesystem::path final_path(path);
  const std::filesystem::path folder =
      final_path.has_parent_path() ? final_path.parent_path() : std::filesystem::path(".");
  std::error_code ec;
  std::filesystem::create_directories(folder, ec);
  if (ec) throw std::runtime_error("cannot create folder " + folder.string() + ": " + ec.message());
  const std::filesystem::path tmp = temp_name(folder, final_path.filename().string(), ::getpid());
  try {
    OutputFile out(tmp);
    out.write(text);
    out.close();
    sync_path(tmp);
    commit_file(tmp.string(), path);
  } catch (...) {
    std::filesystem::remove(tmp, ec);
    throw;
  }
  // Makes the rename durable. The file is in place by now and cannot be put back, so a folder
  // that refuses the sync costs nothing a reader sees.
  try {
    sync_path(folder);
  } catch (const std::exception&) {
  }
}

} // namespace bdem
