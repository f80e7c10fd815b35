#include "drivers/run_sweep.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>

#include "drivers/loading/LoadingTest.hpp"
#include "drivers/run_case.hpp"
#include "io/OutputSet.hpp"
#include "io/Summary.hpp"

namespace bdem {
namespace {

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t"), b = s.find_last_not_of(" \t");
  return a == std::string::npos ? "" : s.substr(a, b - a + 1);
}

bool parse_number(const std::string& s, double& v) {
  if (s.empty()) return false;
  char* end = nullptr;
  errno = 0;
  v = std::strtod(s.c_str(), &end);
  return errno == 0 && end == s.c_str() + s.size() && std::isfinite(v);
}

// Range values as a user would type them: integers without a fraction or exponent ("20", which
// integer keys such as packing.N need and floating keys accept), others to 12 significant digits
// so that 0.1 + 0.2 reads "0.3", the shortest text that reads back as that.
std::string number_text(double v) {
  char buf[64];
  if (v == std::round(v) && std::abs(v) < 1e15) {
    std::snprintf(buf, sizeof buf, "%.0f", v);
    return buf;
  }
  std::snprintf(buf, sizeof buf, "%.12g", v);
  const double r = std::strtod(buf, nullptr);
  for (int digits = 1; digits <= 12; ++digits) {
    std::snprintf(buf, sizeof buf, "%.*g", digits, r);
    if (std::strtod(buf, nullptr) == r) break;
  }
  return buf;
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  for (;;) {
    const auto k = s.find(sep, start);
    parts.push_back(trim(s.substr(start, k == std::string::npos ? k : k - start)));
    if (k == std::string::npos) return parts;
    start = k + 1;
  }
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char ch : s) {
    if (ch == '"') q += '"';
    q += ch;
  }
  return q + "\"";
}

// Dotted names for nested summary fields; arrays of named objects (walls) by name.
void flatten(const nlohmann::json& j, const std::string& prefix,
             std::vector<std::pair<std::string, std::string>>& out) {
  auto name = [&](const std::string& k) { return prefix.empty() ? k : prefix + "." + k; };
  if (j.is_object()) {
    for (const auto& [k, v] : j.items())
      flatten(v, name(k), out);
  } else if (j.is_array()) {
    for (std::size_t i = 0; i < j.size(); ++i) {
      const auto& e = j[i];
      const bool named = e.is_object() && e.contains("name") && e["name"].is_string();
      nlohmann::json rest = e;
      if (named) rest.erase("name");
      flatten(rest, name(named ? e["name"].get<std::string>() : std::to_string(i)), out);
    }
  } else if (j.is_string()) {
    out.emplace_back(prefix, j.get<std::string>());
  } else {
    out.emplace_back(prefix, j.dump());
  }
}

} // namespace

SweepAxis parse_vary(const std::string& spec) {
  auto fail = [&](const std::string& why) {
    return CaseError("--vary " + spec + ": " + why +
                     " (expected KEY=V1,V2,... or KEY=START:STOP:STEP)");
  };
  const auto eq = spec.find('=');
  if (eq == std::string::npos || eq == 0) throw fail("no KEY=");
  SweepAxis a;
  a.key = trim(spec.substr(0, eq));
  const std::string rhs = trim(spec.substr(eq + 1));
  if (rhs.empty()) throw fail("no values");
  if (rhs.find(':') != std::string::npos) {
    const auto r = split(rhs, ':');
    double start, stop, step;
    if (r.size() != 3 || !parse_number(r[0], start) || !parse_number(r[1], stop) ||
        !parse_number(r[2], step))
      throw fail("a range is three numbers START:STOP:STEP");
    if (step == 0) throw fail("STEP is zero");
    const double count = (stop - start) / step;
    if (count < -1e-9) throw fail("STEP goes away from STOP");
    if (count > 1e5) throw fail("more than 100000 values");
    const long n = static_cast<long>(std::floor(count + 1e-9));
    for (long k = 0; k <= n; ++k)
      a.values.push_back(number_text(start + static_cast<double>(k) * step));
  } else {
    a.values = split(rhs, ',');
    for (const auto& v : a.values)
      if (v.empty()) throw fail("an empty value");
  }
  return a;
}

std::vector<std::vector<std::string>> sweep_points(const std::vector<SweepAxis>& axes) {
  std::vector<std::vector<std::string>> points{{}};
  for (const auto& a : axes) {
    std::vector<std::vector<std::string>> next;
    for (const auto& p : points)
      for (const auto& v : a.values) {
        next.push_back(p);
        next.back().push_back(a.key + "=" + v);
      }
    points = std::move(next);
  }
  return axes.empty() ? std::vector<std::vector<std::string>>{} : points;
}

std::string sweep_csv(const std::vector<SweepAxis>& axes, const nlohmann::json& points) {
  std::vector<std::string> columns{"point", "status"};
  for (const auto& a : axes)
    columns.push_back(a.key);
  std::map<std::string, bool> seen;
  for (const auto& c : columns)
    seen[c] = true;
  std::vector<std::map<std::string, std::string>> rows;
  for (const auto& p : points) {
    std::vector<std::pair<std::string, std::string>> fields;
    flatten(p["summary"], "", fields);
    std::map<std::string, std::string> row;
    row["point"] = p["point"].dump();
    row["status"] = p["status"].get<std::string>();
    for (const auto& [k, v] : p["vary"].items())
      row[k] = v.get<std::string>();
    for (const auto& [k, v] : fields) {
      if (!seen[k]) columns.push_back(k), seen[k] = true;
      row[k] = v;
    }
    if (p.contains("error")) row["error"] = p["error"].get<std::string>();
    rows.push_back(std::move(row));
  }
  columns.push_back("error");
  std::string text;
  for (std::size_t c = 0; c < columns.size(); ++c) {
    if (c) text += ',';
    text += csv_field(columns[c]);
  }
  text += "\n";
  for (const auto& row : rows) {
    for (std::size_t c = 0; c < columns.size(); ++c) {
      const auto it = row.find(columns[c]);
      if (c) text += ",";
      if (it != row.end()) text += csv_field(it->second);
    }
    text += "\n";
  }
  return text;
}

namespace {
/// sweep.csv and sweep.json of the points so far, committed together: into the folder when
/// `incomplete` is empty, else into its partial/ with sweep.json saying why.
void write_sweep(const SweepOptions& o, const std::filesystem::path& dir, const std::string& name,
                 const nlohmann::json& varied, const nlohmann::json& points,
                 const std::string& incomplete) {
  nlohmann::json j = {{"case", name}, {"file", o.case_file}, {"varied", varied}};
  if (!incomplete.empty()) {
    j["complete"] = false;
    j["incomplete"] = incomplete;
  }
  j["points"] = points;
  OutputSet set(dir);
  set.write_text("sweep.csv", sweep_csv(o.axes, points));
  set.write_json("sweep.json", j);
  if (incomplete.empty())
    set.commit();
  else
    set.commit_partial();
}
} // namespace

SweepResult run_sweep(const SweepOptions& o) {
  const auto t0 = Clock::now();
  if (o.axes.empty()) throw CaseError("sweep: nothing to vary (give --vary KEY=V1,V2,...)");
  for (std::size_t a = 0; a < o.axes.size(); ++a)
    for (std::size_t b = 0; b < a; ++b)
      if (o.axes[a].key == o.axes[b].key)
        throw CaseError("--vary " + o.axes[a].key + ": the key is varied twice");
  const auto points = sweep_points(o.axes);
  std::vector<CaseConfig> cases;
  for (const auto& p : points) {
    auto all = o.overrides;
    all.insert(all.end(), p.begin(), p.end());
    cases.push_back(load_case(o.case_file, all)); // every point is checked before any solve
    test_for(cases.back(), Command::sweep);       // its test too
  }
  SweepResult r;
  StaticSession session;
  session.solves = static_cast<long>(points.size()); // solver.type = "auto" weighs them all
  const std::filesystem::path dir(o.out_dir);
  nlohmann::json varied = nlohmann::json::array(); // in --vary order (objects sort their keys)
  for (const auto& a : o.axes)
    varied.push_back(a.key);
  for (std::size_t i = 0; i < points.size(); ++i) {
    nlohmann::json point = {{"point", i}, {"vary", nlohmann::json::object()}};
    std::string label;
    for (std::size_t a = 0; a < points[i].size(); ++a) {
      const auto& kv = points[i][a];
      point["vary"][o.axes[a].key] = kv.substr(kv.find('=') + 1);
      if (a) label += ' ';
      label += kv;
    }
    try {
      point["summary"] = find_loading_test(cases[i].test.type).solve_static(cases[i], "", &session);
      point["status"] = "ok";
    } catch (const std::exception& e) {
      // Every point's case was checked above, so what fails here is the model at that point (a
      // mechanism at low CN, no bonds left): a result of the sweep, not its end.
      point["status"] = "error";
      point["error"] = e.what();
      point["summary"] = nlohmann::json::object();
      ++r.failed;
    }
    r.points.push_back(std::move(point));
    // The points so far, into partial/ as the sweep goes (a long or killed sweep keeps them
    // there); the earlier complete sweep of the folder stays until this one is complete.
    if (!o.out_dir.empty())
      write_sweep(o, dir, cases[i].name, varied, r.points,
                  "the sweep stopped after " + std::to_string(i + 1) + " of " +
                      std::to_string(points.size()) + " points");
    if (o.progress) o.progress(i + 1, points.size(), label);
  }
  if (!o.out_dir.empty() && !points.empty())
    write_sweep(o, dir, cases.back().name, varied, r.points,
                r.failed ? std::to_string(r.failed) + " of " + std::to_string(points.size()) +
                               " points could not be solved"
                         : "");
  r.analyses = session.solver ? session.solver->stats().analyses : 0;
  r.packings_built = session.geometry.packings_built;
  r.networks_formed = session.geometry.networks_formed;
  r.seconds = since(t0);
  return r;
}

} // namespace bdem
