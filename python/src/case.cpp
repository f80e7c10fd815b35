#include "case.hpp"

#include <pybind11/stl.h>

#include <cctype>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <variant>

#include "drivers/build_model.hpp"
#include "errors.hpp"
#include "io/CaseFile.hpp"
#include "io/CaseKeys.hpp"

namespace py = pybind11;

namespace bdem::python {
namespace {

std::string toml_string(const std::string& s) {
  std::string q = "\"";
  for (const unsigned char ch : s) {
    if (ch == '"' || ch == '\\') {
      q += '\\';
      q += static_cast<char>(ch);
    } else if (ch < 0x20 || ch == 0x7f) {
      char esc[8];
      std::snprintf(esc, sizeof esc, "\\u%04x", ch);
      q += esc;
    } else {
      q += static_cast<char>(ch);
    }
  }
  return q + "\"";
}

// A key segment as TOML writes it: bare when it may be, quoted otherwise.
std::string toml_key(const std::string& k) {
  bool bare = !k.empty();
  for (const char ch : k)
    bare = bare && (std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '-');
  return bare ? k : toml_string(k);
}

// Nested dicts and dotted keys alike become lines "a.b = value" of one TOML text.
void flatten(const py::dict& d, const std::string& prefix, std::string& text) {
  for (const auto& [k, v] : d) {
    if (!py::isinstance<py::str>(k))
      throw CaseError("case keys are strings, got " + py::repr(k).cast<std::string>());
    std::string key = prefix;
    const std::string name = k.cast<std::string>();
    std::size_t start = 0;
    for (std::size_t dot = name.find('.');; dot = name.find('.', start)) {
      if (!key.empty()) key += '.';
      key += toml_key(name.substr(start, dot == std::string::npos ? dot : dot - start));
      if (dot == std::string::npos) break;
      start = dot + 1;
    }
    if (py::isinstance<py::dict>(v))
      flatten(v.cast<py::dict>(), key, text);
    else
      text += key + " = " + toml_value(v) + "\n";
  }
}

// "<name>" for messages and CaseConfig::file; the case's name stays `name`.
CaseConfig case_from_dict(const py::dict& d, const std::string& name) {
  std::string text;
  flatten(d, "", text);
  const std::string origin = "<" + name + ">";
  CaseConfig c = parse_case(text, origin);
  c.name = name;
  return c;
}

CaseConfig with_overrides(const CaseConfig& c, const std::vector<std::string>& overrides) {
  CaseConfig changed = parse_case(to_toml(c), c.file, overrides);
  changed.name = c.name;
  changed.file = c.file;
  return changed;
}

py::object key_value(const CaseConfig& c, const std::string& path) {
  const CaseKey* key = find_case_key(path);
  if (!key) throw CaseError("unknown key '" + path + "'");
  return std::visit(
      [&](const auto& f) -> py::object {
        const auto& v = f.of_const(c);
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, std::optional<double>>)
          return v ? py::cast(*v) : py::none();
        else
          return py::cast(v);
      },
      key->field);
}

} // namespace

std::string toml_value(const py::handle& v) {
  if (PyBool_Check(v.ptr())) return v.ptr() == Py_True ? "true" : "false";
  if (PyFloat_Check(v.ptr())) return py::repr(v).cast<std::string>(); // shortest round trip
  if (PyIndex_Check(v.ptr()))
    return py::reinterpret_steal<py::object>(PyNumber_Index(v.ptr()))
        .attr("__str__")()
        .cast<std::string>();
  if (py::isinstance<py::str>(v)) return toml_string(v.cast<std::string>());
  if (py::isinstance<py::list>(v) || py::isinstance<py::tuple>(v)) {
    std::string a = "[";
    for (const auto& e : v)
      a += (a.size() > 1 ? ", " : "") + toml_value(e);
    return a + "]";
  }
  throw CaseError("cannot write " + py::repr(v).cast<std::string>() +
                  " as a case value (numbers, booleans, strings and lists of them)");
}

std::vector<std::string> overrides_of(const py::handle& set) {
  std::vector<std::string> out;
  if (set.is_none()) return out;
  if (py::isinstance<py::dict>(set)) {
    for (const auto& [k, v] : set.cast<py::dict>())
      out.push_back(k.cast<std::string>() + "=" + toml_value(v));
    return out;
  }
  for (const auto& kv : set)
    out.push_back(kv.cast<std::string>());
  return out;
}

void register_case(py::module_& m) {
  py::class_<CaseConfig>(m, "Case",
                         "A checked case: every key through bdem's table (io/CaseKeys.cpp).")
      .def_readwrite("name", &CaseConfig::name, "the case's name (out/<name> by default)")
      .def_readonly("file", &CaseConfig::file, "where it came from: a path, or <name> for a dict")
      .def_property_readonly("dimension", [](const CaseConfig& c) { return case_dimension(c); })
      .def(
          "to_toml",
          [](const CaseConfig& c, const std::string& header) { return to_toml(c, header); },
          py::arg("header") = "", "the case as a complete TOML case file (every key)")
      .def(
          "get",
          [](const CaseConfig& c, const std::string& key) {
            return translated(c.file, [&] { return key_value(c, key); });
          },
          py::arg("key"), "one key's value, e.g. case.get(\"bonds.ks_ratio\") (None: unset)")
      .def(
          "with_set",
          [](const CaseConfig& c, const py::object& set) {
            const auto o = overrides_of(set);
            return translated(c.file, [&] { return with_overrides(c, o); });
          },
          py::arg("set"),
          "a copy with keys overridden: {\"bonds.ks_ratio\": 0.2} or [\"bonds.ks_ratio=0.2\"]")
      .def("__repr__",
           [](const CaseConfig& c) { return "<bdem.Case '" + c.name + "' from " + c.file + ">"; });

  m.def(
      "load_case",
      [](const std::string& path, const py::object& set) {
        const auto o = overrides_of(set);
        return translated(path, [&] { return load_case(path, o); });
      },
      py::arg("path"), py::arg("set") = py::none(),
      "Reads and checks a case file; set= overrides keys as --set does.");
  m.def(
      "case_from_dict",
      [](const py::dict& d, const std::string& name, const py::object& set) {
        return translated("<" + name + ">", [&] {
          CaseConfig c = case_from_dict(d, name);
          const auto o = overrides_of(set);
          return o.empty() ? c : with_overrides(c, o);
        });
      },
      py::arg("keys"), py::arg("name") = "case", py::arg("set") = py::none(),
      "A case from a dict of keys, nested ({\"bonds\": {\"kn\": 1e9}}) or dotted "
      "({\"bonds.kn\": 1e9}); keys not given keep their defaults.");
  m.def("_overrides", [](const py::object& set) { return overrides_of(set); });
  m.def(
      "case_keys",
      [] {
        std::vector<std::string> keys;
        for (const CaseKey& k : case_key_table())
          keys.push_back(k.path);
        return keys;
      },
      "Every case key, in the order to_toml writes them.");
}

} // namespace bdem::python
