#include "io/Summary.hpp"

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <unistd.h>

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
  std::error_code ec;
  if (final_path.has_parent_path())
    std::filesystem::create_directories(final_path.parent_path(), ec);
  // Built piecewise: GCC 12 warns falsely (-Wrestrict) on "." + std::string at -O3.
  std::string name = final_path.filename().string();
  name.insert(0, 1, '.');
  name += ".tmp-" + std::to_string(::getpid());
  const std::string tmp = (final_path.parent_path() / name).string();
  {
    std::ofstream out(tmp);
    if (!out) throw std::runtime_error(path + ": cannot write (temporary " + tmp + ")");
    out << text;
    out.close();
    if (!out) {
      std::filesystem::remove(tmp, ec);
      throw std::runtime_error(path + ": write failed");
    }
  }
  commit_file(tmp, path);
}

} // namespace bdem
