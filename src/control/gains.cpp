#include "control/gains.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include "common/key_reader.h"

namespace shoal::control {

Gains load_gains(const std::string& path) {
  return parse_gains(read_text_file(path, "gains file"), path);
}

Gains load_gains_with(const std::string& path, const std::vector<std::string>& overrides) {
  if (overrides.empty()) return load_gains(path);
  YAML::Node root = load_yaml_text(read_text_file(path, "gains file"), path);
  std::string applied;
  for (const std::string& o : overrides) {
    const auto eq = o.find('=');
    const std::string where = o.substr(0, std::min(eq, o.size()));
    const auto dot = where.find('.');
    const bool shaped = eq != std::string::npos && eq + 1 < o.size() && !where.empty() && dot != 0 &&
                        (dot == std::string::npos || (dot + 1 < where.size() && where.find('.', dot + 1) == std::string::npos));
    if (!shaped) throw InputError(path, 0, fmt::format("override '{}' must read section.key=value or key=value", o));
    const std::string section = dot == std::string::npos ? "" : where.substr(0, dot);
    const std::string key = dot == std::string::npos ? where : where.substr(dot + 1);
    YAML::Node parent = section.empty() ? root : root[section];
    if (!parent || !parent.IsMap() || !parent[key])
      throw InputError(path, 0, fmt::format("override '{}': the file has no value '{}' to replace", o, where));
    if (!parent[key].IsScalar())
      throw InputError(path, 0, fmt::format("override '{}': '{}' is a list or a map, not one value", o, where));
    parent[key] = o.substr(eq + 1);
    applied += " " + o;
  }
  YAML::Emitter out;
  out << root;
  // The values are checked as the file's are; a problem names the key and
  // the overrides (the line would be of the rewritten text, not the file).
  try {
    return parse_gains(out.c_str(), path);
  } catch (const InputError& e) {
    throw InputError(path, 0, fmt::format("with --set{}: {}", applied, e.problem()));
  }
}

Gains parse_gains(const std::string& text, const std::string& path) {
  const YAML::Node root = load_yaml_text(text, path);
  KeyReader r(path, root, "");
  Gains g;
  g.source = path;
  g.certified = r.flag("certified");
  if (r.has("certificate")) r.child("certificate");  // written by `shoal design`; checked there
  g.h = r.number("h", 1e-3, 10);
  g.nominal_speed = r.number("nominal_speed", 0.1, 10);
  {
    KeyReader s = r.child("saturation");
    g.saturation.force = s.number("force", 0, 1e6);
    g.saturation.torque = s.number("torque", 0, 1e6);
    s.done();
  }
  {
    KeyReader p = r.child("path_following");
    auto& k = g.path_following;
    k.k1 = p.number("k1");
    k.k2 = p.number("k2");
    k.k3 = p.number("k3");
    k.k4 = p.number("k4");
    k.k5 = p.number("k5");
    k.k6 = p.number("k6");
    k.pace_gain = p.number("pace_gain", 0, 10);
    k.s1_limit = p.number("s1_limit", 1e-3, 1e9);
    k.y1_limit = p.number("y1_limit", 1e-3, 1e9);
    k.ds_limit = p.number("ds_limit", 1e-3, 1e9);
    p.done();
  }
  {
    KeyReader f = r.child("formation");
    auto& k = g.formation;
    k.k1 = f.number("k1");
    k.k2 = f.number("k2");
    k.k3 = f.number("k3");
    k.k4 = f.number("k4");
    k.mu = static_cast<int>(f.number("mu", 1, 16));
    if (k.mu != f.number("mu", 1, 16)) throw InputError(path, 0, "'formation.mu' must be a whole number");
    const auto mu = static_cast<std::size_t>(k.mu);
    k.lambda_s = f.numbers("lambda_s", mu);
    k.lambda_theta = f.numbers("lambda_theta", mu);
    k.a_s = f.numbers("a_s", mu);
    k.a_theta = f.numbers("a_theta", mu);
    k.b_s = f.number("b_s", -1, 1);
    k.b_theta = f.number("b_theta", -1, 1);
    f.done();
  }
  {
    KeyReader a = r.child("gathering");
    auto& k = g.gathering;
    k.speed_gain = a.number("speed_gain", 0, 10);
    k.max_extra_speed = a.number("max_extra_speed", 0, 10);
    k.handover_ds = a.number("handover_ds", 0, 100);
    k.handover_dtheta = a.number("handover_dtheta", 0, 3.2);
    k.lookahead = a.number("lookahead", 0.1, 1000);
    k.keep_clear = a.number("keep_clear", 0, 1000);
    // Feedback that opposes the error: negative, as in path following.
    k.speed_feedback = a.number("speed_feedback", -1e6, 0);
    k.course_feedback = a.number("course_feedback", -1e6, 0);
    k.rate_feedback = a.number("rate_feedback", -1e6, 0);
    a.done();
  }
  r.done();
  return g;
}


}  // namespace shoal::control
