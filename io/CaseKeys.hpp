#pragma once
// The one table of case keys: for each key its TOML path, its field in CaseConfig (whose type is
// the key's type and whose initial value is its default), its bounds or allowed values, and its
// help. Reading and checking a case (io/CaseReader.cpp), writing one (to_toml), the unknown-key
// check, `bdem static --help` and the tests of docs/case-files.md all go through it.
// A new key: its field (with its default) in a struct of io/CaseFile.hpp, its entry in the table
// (io/CaseKeys.cpp), and its row in docs/case-files.md (tests/test_case_keys.cpp gives the row's
// type and default).
#include <cstdint>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

#include "io/CaseFile.hpp"

namespace bdem {

/// A real key's range, each end inclusive or not. The bounds are far outside physical use; they
/// keep every product the solvers form finite (docs/case-files.md, "Ranges").
struct NumberRange {
  double lo, hi;
  bool lo_open = false, hi_open = false;
  bool holds(double v) const {
    return (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
  }
  /// "[1e-6, 1e24]", "(0, 1]".
  std::string text() const;
  /// What `v` (outside the range) breaks: "must be >= 2 (range [2, 5])".
  std::string problem(double v) const;
};

/// An integer key's range, both ends inclusive, checked on the int64 that TOML reads.
struct IntegerRange {
  std::int64_t lo, hi;
  std::string text() const;
};

/// 1e-06 as 1e-6, 1e+24 as 1e24 (%g otherwise): numbers in ranges and defaults.
std::string short_number(double v);

/// Access to one field of a CaseConfig.
template <class T>
struct CaseField {
  T& (*of)(CaseConfig&);
  const T& (*of_const)(const CaseConfig&);
};

/// The field types a key may have: its kind follows from it (a number, an optional number, an
/// integer, a string, an array of strings).
using AnyCaseField =
    std::variant<CaseField<double>, CaseField<std::optional<double>>, CaseField<int>,
                 CaseField<long>, CaseField<std::string>, CaseField<std::vector<std::string>>>;

/// The field `(config.*Section).*Member`, e.g. case_field<&CaseConfig::bonds, &BondsConfig::kn>.
template <auto Section, auto Member>
constexpr auto case_field() {
  using T = std::remove_cvref_t<decltype((std::declval<CaseConfig&>().*Section).*Member)>;
  return CaseField<T>{[](CaseConfig& c) -> T& { return (c.*Section).*Member; },
                      [](const CaseConfig& c) -> const T& { return (c.*Section).*Member; }};
}

struct CaseKey {
  std::string path; ///< "section.name"
  AnyCaseField field;
  std::string help;                   ///< one line for --help (without range and default)
  std::optional<NumberRange> range;   ///< real keys: every one has its range
  std::optional<IntegerRange> irange; ///< integer keys
  std::vector<std::string> choices;   ///< strings and arrays of strings: the allowed values
                                      ///< (empty: any)
  /// The default when it is not the field's initial value (an optional key, or a default that
  /// follows from other keys): "0.01 d", "bonds.kn", "none".
  std::string default_text;
  /// to_toml writes the key only where this holds (null: always; an unset optional: never).
  bool (*written_if)(const CaseConfig&) = nullptr;
  /// A case may give the key only where this holds (null: always), e.g. packing.nx only with
  /// packing.type = "cubic"; `accepted_text` says where ("packing.type = \"cubic\"").
  bool (*accepted_if)(const CaseConfig&) = nullptr;
  std::string accepted_text;

  bool is_number() const {
    return std::holds_alternative<CaseField<double>>(field) ||
           std::holds_alternative<CaseField<std::optional<double>>>(field);
  }
  bool is_integer() const {
    return std::holds_alternative<CaseField<int>>(field) ||
           std::holds_alternative<CaseField<long>>(field);
  }
  bool is_string() const { return std::holds_alternative<CaseField<std::string>>(field); }
  bool is_list() const {
    return std::holds_alternative<CaseField<std::vector<std::string>>>(field);
  }
  bool is_optional() const {
    return std::holds_alternative<CaseField<std::optional<double>>>(field);
  }
  std::string section() const { return path.substr(0, path.find('.')); }
  std::string name() const { return path.substr(path.find('.') + 1); }

  /// The key's type as docs/case-files.md's table gives it: "number in [1e-6, 1e24]",
  /// "integer in [2, 100000]", "`\"a\"` or `\"b\"`", "string", "array of ...".
  std::string type_markdown() const;
  /// The default as the docs' table gives it: "1e9", "`\"triangle\"`", "`[\"bottom\"]`" or
  /// default_text.
  std::string default_markdown() const;
  /// The default as --help gives it (strings and arrays without markdown).
  std::string default_plain() const;
};

/// Every key, in the order to_toml writes them (each section's keys together).
const std::vector<CaseKey>& case_key_table();

/// The key at `path`, or null.
const CaseKey* find_case_key(const std::string& path);

} // namespace bdem
