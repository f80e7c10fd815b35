// Case files on disk: what may be read as one, and reading it.
#include <cerrno>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <system_error>

#include "io/CaseFile.hpp"

namespace bdem {

void require_regular_file(const std::string& path, const std::string& what) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec); // follows links: a link to a file is fine
  if (ec) throw CaseError(path + ": cannot open the " + what + ": " + ec.message());
  const char* kind = nullptr;
  switch (st.type()) {
  case fs::file_type::regular:
    break;
  case fs::file_type::directory:
    kind = "a directory";
    break;
  case fs::file_type::fifo:
    kind = "a FIFO"; // opening it would wait for a writer
    break;
  case fs::file_type::character:
  case fs::file_type::block:
    kind = "a device";
    break;
  case fs::file_type::socket:
    kind = "a socket";
    break;
  default:
    kind = "not a regular file";
  }
  if (kind) throw CaseError(path + ": the " + what + " is " + kind + ", not a regular file");
}

CaseConfig load_case(const std::string& path, const std::vector<std::string>& overrides) {
  require_regular_file(path, "case file");
  // A case is a few hundred bytes; a huge file is a wrong path, not a case to read into memory.
  constexpr std::uintmax_t kMaxCaseBytes = std::uintmax_t{16} << 20;
  std::error_code ec;
  if (std::filesystem::file_size(path, ec) > kMaxCaseBytes && !ec)
    throw CaseError(path + ": the case file is larger than 16 MiB: not a case file");
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw CaseError(path +
                    ": cannot open the case file: " + std::generic_category().message(errno));
  std::stringstream s;
  s << in.rdbuf();
  if (in.bad()) throw CaseError(path + ": cannot read the case file");
  return parse_case(s.str(), path, overrides);
}

} // namespace bdem
