#pragma once
// Readable names for parameterised tests (TEST_P): gtest allows only letters, digits and '_' in a
// name, so 0.25 is written 0p25 and -0.2 minus0p2; {{"r", 0.2}, {"dwr", 0.5}} names r = 0.2,
// dwr = 0.5 "r0p2_dwr0p5". A name must not be empty, and the names of one instantiation must
// differ. (The names are built with +=: GCC 12 warns, wrongly, of overlapping copies (-Wrestrict)
// in "literal" + std::string.)
#include <charconv>
#include <initializer_list>
#include <string>
#include <string_view>

namespace bdem::test {

/// `v` in its shortest round-trip form, '.' written 'p', '-' "minus", '+' dropped.
inline std::string param_name(double v) {
  char buf[32];
  const std::string_view s(buf, std::to_chars(buf, buf + sizeof buf, v).ptr - buf);
  std::string out;
  for (char c : s)
    if (c == '.')
      out += 'p';
    else if (c == '-')
      out += "minus";
    else if (c != '+')
      out += c;
  return out;
}

/// The letters and digits of `text`, each run of anything else between them written as one '_':
/// "-ksp_max_it 2" -> "ksp_max_it_2".
inline std::string param_name(std::string_view text) {
  std::string out;
  bool gap = false;
  for (char c : text) {
    if ((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9')) {
      if (gap && !out.empty()) out += '_';
      out += c;
      gap = false;
    } else {
      gap = true;
    }
  }
  return out;
}

/// A labelled value of a name.
struct Named {
  std::string_view label;
  double value;
};

/// `word` (if any), then each label with its value, joined by '_': ("hanging", {{"r", 0.2}}) ->
/// "hanging_r0p2".
inline std::string param_name(std::string_view word, std::initializer_list<Named> values) {
  std::string out = param_name(word);
  for (const Named& v : values) {
    if (!out.empty()) out += '_';
    out += v.label;
    out += param_name(v.value);
  }
  return out;
}
inline std::string param_name(std::initializer_list<Named> values) {
  return param_name("", values);
}

} // namespace bdem::test
