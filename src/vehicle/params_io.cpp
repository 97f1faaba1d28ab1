#include "vehicle/params_io.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <vector>

#include <fmt/format.h>

#include "common/input_error.h"

namespace shoal::vehicle {

namespace {

int line_of(const YAML::Node& n) { return n.Mark().line >= 0 ? n.Mark().line + 1 : 0; }

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "cannot open file");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

YAML::Node parse_yaml(std::string_view text, const std::string& file) {
  try {
    return YAML::Load(std::string(text));
  } catch (const YAML::Exception& e) {
    throw InputError(file, e.mark.line >= 0 ? e.mark.line + 1 : 0, fmt::format("YAML syntax error: {}", e.msg));
  }
}

// yaml-cpp would take "0x10", ".inf" or "1_000"; a parameter file should say
// exactly one finite decimal number, so parse the scalar ourselves.
double number(const YAML::Node& n, const std::string& file, const std::string& key) {
  if (!n.IsScalar()) throw InputError(file, line_of(n), fmt::format("'{}' must be a number", key));
  std::string_view s = n.Scalar();
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  double v = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || ec != std::errc() || end != s.data() + s.size()) {
    throw InputError(file, line_of(n), fmt::format("'{}' must be a number, not '{}'", key, n.Scalar()));
  }
  if (!std::isfinite(v)) throw InputError(file, line_of(n), fmt::format("'{}' must be finite", key));
  return v;
}

// The keys of a mapping with their nodes, refusing unknown and repeated keys.
struct Fields {
  std::map<std::string, std::pair<YAML::Node, int>> by_key;  // value node, line of the key
  const std::string& file;
  int map_line;

  Fields(const YAML::Node& map, const std::string& f, const std::vector<std::string>& known, const char* what)
      : file(f), map_line(line_of(map)) {
    if (!map.IsMap()) throw InputError(file, line_of(map), fmt::format("expected a mapping ({})", what));
    for (const auto& kv : map) {
      const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : "?";
      const int line = line_of(kv.first);
      if (std::find(known.begin(), known.end(), key) == known.end()) {
        std::string list;
        for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
        throw InputError(file, line, fmt::format("unknown key '{}' (expected {})", key, list));
      }
      if (auto it = by_key.find(key); it != by_key.end()) {
        throw InputError(file, line, fmt::format("duplicate key '{}' (first on line {})", key, it->second.second));
      }
      by_key.emplace(key, std::make_pair(kv.second, line));
    }
  }
  bool has(const std::string& key) const { return by_key.count(key) != 0; }
  const YAML::Node& node(const std::string& key) const {
    auto it = by_key.find(key);
    if (it == by_key.end()) throw InputError(file, map_line, fmt::format("missing key '{}'", key));
    return it->second.first;
  }
  int line(const std::string& key) const {
    auto it = by_key.find(key);
    return it == by_key.end() ? map_line : it->second.second;
  }
  double num(const std::string& key) const { return number(node(key), file, key); }
  std::vector<double> list(const std::string& key, std::size_t n) const {
    const YAML::Node& v = node(key);
    if (!v.IsSequence() || (n != 0 && v.size() != n)) {
      throw InputError(file, line(key), n ? fmt::format("'{}' must be a list of {} numbers", key, n)
                                          : fmt::format("'{}' must be a list of numbers", key));
    }
    std::vector<double> out;
    for (const auto& x : v) out.push_back(number(x, file, key));
    return out;
  }
};

const std::vector<std::string> kParamKeys = {"name", "stand_in", "m",    "Iz",   "X_udot", "Y_vdot", "N_rdot",
                                             "X_uu", "X_vv",     "Y_uv", "Y_r",  "Y_vv",   "N_uv",   "N_vv",
                                             "N_ur", "max_speed"};

}  // namespace

std::optional<ParamProblem> check_physical(const Params& p) {
  if (!(p.m > 0)) return ParamProblem{"m", fmt::format("mass m = {} kg must be > 0", p.m)};
  if (!(p.Iz > 0)) return ParamProblem{"Iz", fmt::format("moment of inertia Iz = {} kg m^2 must be > 0", p.Iz)};
  if (!(p.m_u() > 0)) return ParamProblem{"X_udot", fmt::format("m_u = m - X_udot = {} kg must be > 0", p.m_u())};
  if (!(p.m_v() > 0)) return ParamProblem{"Y_vdot", fmt::format("m_v = m - Y_vdot = {} kg must be > 0", p.m_v())};
  if (!(p.m_r() > 0)) {
    return ParamProblem{"N_rdot", fmt::format("m_r = Iz - N_rdot = {} kg m^2 must be > 0", p.m_r())};
  }
  if (p.X_uu > 0) {
    return ParamProblem{"X_uu", fmt::format("surge drag X_uu = {} must be <= 0 (drag opposes the motion)", p.X_uu)};
  }
  if (p.Y_vv > 0) {
    return ParamProblem{"Y_vv",
                        fmt::format("cross-flow drag Y_vv (Y_v|v|) = {} must be <= 0 (drag opposes the motion)", p.Y_vv)};
  }
  if (!(p.max_speed > 0)) return ParamProblem{"max_speed", fmt::format("max_speed = {} m/s must be > 0", p.max_speed)};
  return std::nullopt;
}

Params parse_params(std::string_view text, const std::string& file) {
  const YAML::Node root = parse_yaml(text, file);
  const Fields f(root, file, kParamKeys, "vehicle parameters: m, Iz, X_udot, ...");
  Params p;
  p.source = file;
  if (f.has("name")) {
    const YAML::Node& n = f.node("name");
    if (!n.IsScalar()) throw InputError(file, f.line("name"), "'name' must be a plain string");
    p.name = n.Scalar();
  } else {
    p.name = std::filesystem::path(file).stem().string();
  }
  {
    const YAML::Node& n = f.node("stand_in");
    const std::string s = n.IsScalar() ? n.Scalar() : "";
    if (s != "true" && s != "false") throw InputError(file, f.line("stand_in"), "'stand_in' must be true or false");
    p.stand_in = s == "true";
  }
  // Every coefficient is required: a forgotten one must not silently be zero.
  struct Slot {
    const char* key;
    double Params::*field;
  };
  static constexpr Slot slots[] = {{"m", &Params::m},           {"Iz", &Params::Iz},       {"X_udot", &Params::X_udot},
                                   {"Y_vdot", &Params::Y_vdot}, {"N_rdot", &Params::N_rdot}, {"X_uu", &Params::X_uu},
                                   {"X_vv", &Params::X_vv},     {"Y_uv", &Params::Y_uv},   {"Y_r", &Params::Y_r},
                                   {"Y_vv", &Params::Y_vv},     {"N_uv", &Params::N_uv},   {"N_vv", &Params::N_vv},
                                   {"N_ur", &Params::N_ur},     {"max_speed", &Params::max_speed}};
  for (const Slot& s : slots) p.*s.field = f.num(s.key);
  if (auto bad = check_physical(p)) throw InputError(file, f.line(bad->key), bad->problem);
  return p;
}

Params load_params(const std::string& path) { return parse_params(read_text(path), path); }

Current parse_current(const YAML::Node& node, const std::string& file) {
  if (!node.IsMap()) throw InputError(file, line_of(node), "a current must be a mapping with 'kind'");
  const YAML::Node kind_node = node["kind"];
  if (!kind_node || !kind_node.IsScalar()) {
    throw InputError(file, line_of(node), "a current needs 'kind: none | uniform | linear | grid'");
  }
  const std::string kind = kind_node.Scalar();
  if (kind == "none") {
    Fields f(node, file, {"kind"}, "current");
    return {};
  }
  if (kind == "uniform") {
    Fields f(node, file, {"kind", "velocity"}, "current");
    const auto v = f.list("velocity", 2);
    return Current::uniform(v[0], v[1]);
  }
  if (kind == "linear") {
    Fields f(node, file, {"kind", "velocity", "origin", "gradient"}, "current");
    const auto v = f.list("velocity", 2), o = f.list("origin", 2);
    const YAML::Node& g = f.node("gradient");
    if (!g.IsSequence() || g.size() != 2 || !g[0].IsSequence() || !g[1].IsSequence() || g[0].size() != 2 ||
        g[1].size() != 2) {
      throw InputError(file, f.line("gradient"), "'gradient' must be [[dvx/dx, dvx/dy], [dvy/dx, dvy/dy]]");
    }
    return Current::linear(v[0], v[1], o[0], o[1], number(g[0][0], file, "gradient"), number(g[0][1], file, "gradient"),
                           number(g[1][0], file, "gradient"), number(g[1][1], file, "gradient"));
  }
  if (kind == "grid") {
    Fields f(node, file, {"kind", "origin", "spacing", "vx", "vy"}, "current");
    const auto o = f.list("origin", 2), sp = f.list("spacing", 2);
    if (!(sp[0] > 0) || !(sp[1] > 0)) throw InputError(file, f.line("spacing"), "'spacing' must be two numbers > 0");
    CurrentGrid g;
    g.x0 = o[0];
    g.y0 = o[1];
    g.dx = sp[0];
    g.dy = sp[1];
    auto table = [&](const char* key, std::vector<double>& out) {
      const YAML::Node& rows = f.node(key);
      if (!rows.IsSequence() || rows.size() < 2) {
        throw InputError(file, f.line(key), fmt::format("'{}' must be a list of at least 2 rows", key));
      }
      int ny = 0;
      for (const auto& row : rows) {
        if (!row.IsSequence() || row.size() < 2) {
          throw InputError(file, line_of(row), fmt::format("a row of '{}' must be a list of at least 2 numbers", key));
        }
        if (ny == 0) g.nx = g.nx ? g.nx : static_cast<int>(row.size());
        if (static_cast<int>(row.size()) != g.nx) {
          throw InputError(file, line_of(row),
                           fmt::format("every row of '{}' and '{}' must have {} values, this one has {}", "vx", "vy",
                                       g.nx, row.size()));
        }
        for (const auto& x : row) out.push_back(number(x, file, key));
        ++ny;
      }
      if (g.ny != 0 && ny != g.ny) {
        throw InputError(file, f.line(key), fmt::format("'vy' has {} rows, 'vx' has {}", ny, g.ny));
      }
      g.ny = ny;
    };
    table("vx", g.vx);
    table("vy", g.vy);
    return Current::grid(std::move(g));
  }
  throw InputError(file, line_of(kind_node),
                   fmt::format("unknown current kind '{}' (expected none, uniform, linear, grid)", kind));
}

Current load_current(const std::string& path) { return parse_current(parse_yaml(read_text(path), path), path); }

}  // namespace shoal::vehicle
