#include "app/process.hpp"

#include <cstdlib>
#include <cstring>
#include <string>
#include <unistd.h>

namespace bdem {

void use_huge_pages(char** argv) {
  if (std::getenv("BDEM_SMALL_PAGES")) return;
  const char* t = std::getenv("GLIBC_TUNABLES");
  const std::string tunables = t ? t : "";
  if (tunables.find("glibc.malloc.hugetlb") != std::string::npos) return;
  const std::string value =
      tunables.empty() ? "glibc.malloc.hugetlb=1" : tunables + ":glibc.malloc.hugetlb=1";
  if (::setenv("GLIBC_TUNABLES", value.c_str(), 1) != 0) return;
  ::execv("/proc/self/exe", argv); // only returns on failure: carry on with small pages
  ::unsetenv("GLIBC_TUNABLES");
  if (t) ::setenv("GLIBC_TUNABLES", t, 1);
}

} // namespace bdem
