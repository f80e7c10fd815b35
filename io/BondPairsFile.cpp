#include "io/BondPairsFile.hpp"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <fstream>
#include <string_view>
#include <system_error>
#include <utility>

#include "io/CaseFile.hpp"

namespace bdem {
namespace {

std::string_view trimmed(std::string_view s) {
  const auto first = s.find_first_not_of(" \t\r");
  if (first == std::string_view::npos) return {};
  return s.substr(first, s.find_last_not_of(" \t\r") - first + 1);
}

// 'text' + what (built by appending: GCC 12 warns of a false overlap in "'" + std::string).
std::string quoted(std::string_view text, const char* what) {
  std::string s = "'";
  s.append(text);
  s += "' ";
  s += what;
  return s;
}

// The two fields of "i, j" as integers, or what is wrong with the line.
std::string parse_pair(std::string_view line, long long& i, long long& j) {
  const auto comma = line.find(',');
  if (comma == std::string_view::npos || line.find(',', comma + 1) != std::string_view::npos)
    return quoted(line, "is not two ids \"i, j\"");
  long long* out[2] = {&i, &j};
  const std::string_view field[2] = {trimmed(line.substr(0, comma)),
                                     trimmed(line.substr(comma + 1))};
  for (int k = 0; k < 2; ++k) {
    const char* end = field[k].data() + field[k].size();
    const auto [ptr, ec] = std::from_chars(field[k].data(), end, *out[k]);
    if (field[k].empty() || ec != std::errc() || ptr != end)
      return quoted(field[k], "is not an integer particle id");
  }
  return {};
}

bool names_columns(std::string_view line) {
  for (const char ch : line)
    if ((ch >= '0' && ch <= '9') || ch == '-' || ch == '+') return false;
  return true;
}

} // namespace

std::vector<BondPair> read_bond_pairs(const std::string& path, std::size_t particles) {
  require_regular_file(path, "bonds.pairs file");
  std::ifstream in(path);
  if (!in)
    throw CaseError(
        path + ": cannot open the bonds.pairs file: " + std::generic_category().message(errno));
  struct Numbered {
    BondPair pair;
    long line;
  };
  std::vector<Numbered> rows;
  std::vector<std::string> bad;
  std::size_t bad_count = 0;
  const auto refuse = [&](long line, const std::string& what) {
    ++bad_count;
    if (bad.size() < 5) bad.push_back(path + ":" + std::to_string(line) + ": " + what);
  };
  long number = 0;
  bool seen_row = false;
  for (std::string text; std::getline(in, text);) {
    ++number;
    const std::string_view line = trimmed(text);
    if (line.empty() || line[0] == '#') continue;
    if (!seen_row && names_columns(line)) { // the header
      seen_row = true;
      continue;
    }
    seen_row = true;
    long long i = 0, j = 0;
    if (std::string why = parse_pair(line, i, j); !why.empty()) {
      refuse(number, why);
      continue;
    }
    const auto n = static_cast<long long>(particles);
    if (i < 0 || j < 0 || i >= n || j >= n) {
      refuse(number, "particle id " + std::to_string(i < 0 || i >= n ? i : j) +
                         " out of range: the packing has " + std::to_string(particles) +
                         " particles (ids 0 to " + std::to_string(n - 1) + ")");
      continue;
    }
    if (i == j) {
      refuse(number, "pair (" + std::to_string(i) + ", " + std::to_string(j) + ") bonds particle " +
                         std::to_string(i) + " to itself");
      continue;
    }
    rows.push_back(
        {{static_cast<std::int32_t>(std::min(i, j)), static_cast<std::int32_t>(std::max(i, j))},
         number});
  }
  if (in.bad()) throw CaseError(path + ": cannot read the bonds.pairs file");
  std::stable_sort(rows.begin(), rows.end(), [](const Numbered& a, const Numbered& b) {
    return a.pair.i != b.pair.i ? a.pair.i < b.pair.i : a.pair.j < b.pair.j;
  });
  std::vector<BondPair> pairs;
  pairs.reserve(rows.size());
  for (std::size_t k = 0; k < rows.size(); ++k) {
    if (k > 0 && rows[k].pair == rows[k - 1].pair) {
      // Stable: rows[k - 1] is the earlier line.
      refuse(rows[k].line, "pair (" + std::to_string(rows[k].pair.i) + ", " +
                               std::to_string(rows[k].pair.j) + ") repeats line " +
                               std::to_string(rows[k - 1].line) + " (in either order)");
      continue;
    }
    pairs.push_back(rows[k].pair);
  }
  if (bad_count == 1) throw CaseError(bad[0]);
  if (bad_count > 1) {
    std::string all = path + ": " + std::to_string(bad_count) + " bad pairs, the first:";
    for (const auto& b : bad)
      all += "\n  " + b;
    throw CaseError(all);
  }
  if (pairs.empty()) throw CaseError(path + ": the bonds.pairs file holds no pairs");
  return pairs;
}

} // namespace bdem
