#include "design/certificate_io.h"

#include <cmath>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include "common/key_reader.h"
#include "design/laws.h"

namespace shoal::design {

namespace {

void emit_matrix(YAML::Emitter& out, const Eigen::MatrixXd& m) {
  out << YAML::BeginSeq;
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    out << YAML::Flow << YAML::BeginSeq;
    for (Eigen::Index j = 0; j < m.cols(); ++j) out << m(i, j);
    out << YAML::EndSeq;
  }
  out << YAML::EndSeq;
}

void emit_vector(YAML::Emitter& out, const Eigen::VectorXd& v) {
  out << YAML::Flow << YAML::BeginSeq;
  for (Eigen::Index i = 0; i < v.size(); ++i) out << v(i);
  out << YAML::EndSeq;
}

template <class T>
void emit_list(YAML::Emitter& out, const std::vector<T>& v) {
  out << YAML::Flow << YAML::BeginSeq;
  for (const T& x : v) out << x;
  out << YAML::EndSeq;
}

void emit_gains(YAML::Emitter& out, const control::Gains& g) {
  out << YAML::Key << "certified" << YAML::Value << g.certified;
  out << YAML::Key << "h" << YAML::Value << g.h;
  out << YAML::Key << "nominal_speed" << YAML::Value << g.nominal_speed;
  out << YAML::Key << "saturation" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "force" << YAML::Value << g.saturation.force;
  out << YAML::Key << "torque" << YAML::Value << g.saturation.torque << YAML::EndMap;
  const auto& p = g.path_following;
  out << YAML::Key << "path_following" << YAML::Value << YAML::BeginMap;
  for (const auto& [k, v] : {std::pair{"k1", p.k1}, {"k2", p.k2}, {"k3", p.k3}, {"k4", p.k4}, {"k5", p.k5},
                             {"k6", p.k6}, {"pace_gain", p.pace_gain}, {"s1_limit", p.s1_limit}, {"y1_limit", p.y1_limit},
                             {"ds_limit", p.ds_limit}})
    out << YAML::Key << k << YAML::Value << v;
  out << YAML::EndMap;
  const auto& f = g.formation;
  out << YAML::Key << "formation" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "k1" << YAML::Value << f.k1 << YAML::Key << "k2" << YAML::Value << f.k2;
  out << YAML::Key << "k3" << YAML::Value << f.k3 << YAML::Key << "k4" << YAML::Value << f.k4;
  out << YAML::Key << "mu" << YAML::Value << f.mu;
  out << YAML::Key << "lambda_s" << YAML::Value;
  emit_list(out, f.lambda_s);
  out << YAML::Key << "lambda_theta" << YAML::Value;
  emit_list(out, f.lambda_theta);
  out << YAML::Key << "a_s" << YAML::Value;
  emit_list(out, f.a_s);
  out << YAML::Key << "a_theta" << YAML::Value;
  emit_list(out, f.a_theta);
  out << YAML::Key << "b_s" << YAML::Value << f.b_s << YAML::Key << "b_theta" << YAML::Value << f.b_theta;
  out << YAML::EndMap;
  const auto& a = g.gathering;
  out << YAML::Key << "gathering" << YAML::Value << YAML::BeginMap;
  for (const auto& [k, v] : {std::pair{"speed_gain", a.speed_gain}, {"max_extra_speed", a.max_extra_speed},
                             {"handover_ds", a.handover_ds}, {"handover_dtheta", a.handover_dtheta},
                             {"lookahead", a.lookahead}, {"keep_clear", a.keep_clear},
                             {"speed_feedback", a.speed_feedback},
                             {"course_feedback", a.course_feedback},
                             {"rate_feedback", a.rate_feedback}})
    out << YAML::Key << k << YAML::Value << v;
  out << YAML::EndMap;
}

void emit_law(YAML::Emitter& out, const LawCertificate& c) {
  out << YAML::Key << law_name(c.law) << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "valid" << YAML::Value << c.valid;
  if (!c.valid) out << YAML::Key << "reason" << YAML::Value << c.reason;
  out << YAML::Key << "lift" << YAML::Value << c.lift;
  out << YAML::Key << "subdivisions" << YAML::Value << c.subdivisions;
  out << YAML::Key << "cuts" << YAML::Value;
  emit_list(out, c.cuts);
  out << YAML::Key << "states" << YAML::Value;
  emit_list(out, c.states);
  out << YAML::Key << "blocks" << YAML::Value;
  emit_list(out, c.blocks);
  out << YAML::Key << "T" << YAML::Value;
  emit_matrix(out, c.T);
  out << YAML::Key << "M" << YAML::Value;
  emit_matrix(out, c.M);
  out << YAML::Key << "c" << YAML::Value;
  emit_vector(out, c.c);
  out << YAML::Key << "rho" << YAML::Value << c.rho;
  out << YAML::Key << "absorbing" << YAML::Value;
  emit_vector(out, c.absorbing);
  out << YAML::Key << "bounds" << YAML::Value << YAML::BeginMap;
  for (std::size_t i = 0; i < c.states.size() && static_cast<Eigen::Index>(i) < c.bounds.size(); ++i)
    out << YAML::Key << c.states[i] << YAML::Value << c.bounds(static_cast<Eigen::Index>(i));
  out << YAML::EndMap;
  out << YAML::Key << "force_share" << YAML::Value << c.force_share;
  out << YAML::Key << "torque_share" << YAML::Value << c.torque_share;
  // Only a sector-bound certificate says so (absent: saturation shown inactive).
  if (c.force_sector != 1 || c.torque_sector != 1)
    out << YAML::Key << "sector" << YAML::Value << YAML::Flow << YAML::BeginSeq << c.force_sector << c.torque_sector
        << YAML::EndSeq;
  if (c.law == Law::gathering || c.window) out << YAML::Key << "periods" << YAML::Value << c.periods;
  if (c.law == Law::gathering) out << YAML::Key << "admissible_periods" << YAML::Value << c.admissible_periods;
  if (c.window) {
    out << YAML::Key << "window" << YAML::Value << true;
    out << YAML::Key << "transient" << YAML::Value << YAML::BeginMap;
    for (std::size_t i = 0; i < c.states.size() && static_cast<Eigen::Index>(i) < c.transient.size(); ++i)
      out << YAML::Key << c.states[i] << YAML::Value << c.transient(static_cast<Eigen::Index>(i));
    out << YAML::EndMap;
  }
  out << YAML::EndMap;
}

void emit_box(YAML::Emitter& out, const UncertaintyBox& box) {
  out << YAML::BeginMap;
  out << YAML::Key << "coefficients" << YAML::Value << YAML::BeginMap;
  for (std::size_t i = 0; i < box.names.size(); ++i) out << YAML::Key << box.names[i] << YAML::Value << box.relative[i];
  out << YAML::EndMap;
  out << YAML::Key << "speed" << YAML::Value << YAML::Flow << YAML::BeginSeq << box.speed.lo << box.speed.hi
      << YAML::EndSeq;
  out << YAML::Key << "curvature" << YAML::Value << box.curvature;
  out << YAML::Key << "leader_curvature" << YAML::Value << box.leader_curvature;
  const MeasurementBounds& m = box.measurement;
  out << YAML::Key << "measurement" << YAML::Value << YAML::Flow << YAML::BeginMap;
  for (const auto& [k, v] : {std::pair{"s1", m.s1}, {"y1", m.y1}, {"psi", m.psi}, {"du", m.du}, {"dr", m.dr},
                             {"distance", m.distance}, {"bearing", m.bearing}})
    out << YAML::Key << k << YAML::Value << v;
  out << YAML::EndMap;
  out << YAML::Key << "gathering" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key << "along"
      << YAML::Value << box.gathering_along << YAML::Key << "across" << YAML::Value << box.gathering_across
      << YAML::EndMap;
  out << YAML::Key << "avoidance_geometry" << YAML::Value << YAML::Flow << YAML::BeginSeq << box.avoidance_geometry.lo
      << box.avoidance_geometry.hi << YAML::EndSeq;
  if (const FormationStart& s = box.formation_start; s.stated) {
    out << YAML::Key << "formation_start" << YAML::Value << YAML::Flow << YAML::BeginMap;
    for (const auto& [k, v] : {std::pair{"ds", s.ds}, {"dtheta", s.dtheta}, {"dV", s.dV}, {"dpsi", s.dpsi}, {"r", s.r},
                               {"v", s.v}})
      out << YAML::Key << k << YAML::Value << v;
    out << YAML::EndMap;
  }
  out << YAML::EndMap;
}

// The box as the certificate echoes it, normalized for comparison.
std::string box_echo(const UncertaintyBox& box) {
  YAML::Emitter out;
  out.SetDoublePrecision(12);
  emit_box(out, box);
  return YAML::Dump(YAML::Load(out.c_str()));
}

Eigen::MatrixXd read_matrix(KeyReader& r, const std::string& key) {
  const YAML::Node n = r.node()[key];
  r.mark_read(key);
  if (!n || !n.IsSequence()) r.fail(n ? n : r.node(), fmt::format("'{}' must be a list of rows", r.path_of(key)));
  const auto rows = static_cast<Eigen::Index>(n.size());
  const auto cols = rows ? static_cast<Eigen::Index>(n[0].size()) : 0;
  Eigen::MatrixXd m(rows, cols);
  for (Eigen::Index i = 0; i < rows; ++i) {
    const YAML::Node row = n[static_cast<std::size_t>(i)];
    if (!row.IsSequence() || static_cast<Eigen::Index>(row.size()) != cols)
      r.fail(row, fmt::format("'{}' row {} must have {} numbers", r.path_of(key), i + 1, cols));
    for (Eigen::Index j = 0; j < cols; ++j) {
      try {
        m(i, j) = row[static_cast<std::size_t>(j)].as<double>();
      } catch (const YAML::Exception&) {
        r.fail(row, fmt::format("'{}' must hold numbers", r.path_of(key)));
      }
    }
  }
  return m;
}

Eigen::VectorXd read_vector(KeyReader& r, const std::string& key) {
  const YAML::Node n = r.node()[key];
  if (!n || !n.IsSequence()) {
    r.mark_read(key);
    r.fail(n ? n : r.node(), fmt::format("'{}' must be a list of numbers", r.path_of(key)));
  }
  const auto v = r.numbers(key, n.size());
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

std::vector<std::string> read_names(KeyReader& r, const std::string& key) {
  const YAML::Node n = r.node()[key];
  r.mark_read(key);
  if (!n || !n.IsSequence()) r.fail(n ? n : r.node(), fmt::format("'{}' must be a list of names", r.path_of(key)));
  std::vector<std::string> out;
  for (const auto& x : n) out.push_back(x.as<std::string>());
  return out;
}

LawCertificate read_law(KeyReader r, Law law) {
  LawCertificate c;
  c.law = law;
  c.valid = r.flag("valid");
  if (r.has("reason")) {
    r.mark_read("reason");
    c.reason = r.node()["reason"].as<std::string>();
  }
  // Bounded so that a recomputation stays within seconds.
  c.lift = static_cast<int>(r.number("lift", 1, 1000));
  c.subdivisions = static_cast<int>(r.number("subdivisions", 1, 4));
  {
    const YAML::Node n = r.node()["cuts"];
    const auto v = r.numbers("cuts", n && n.IsSequence() ? n.size() : 0);
    for (double x : v) {
      if (!(x >= 1 && x <= 64 && x == std::floor(x)))
        r.fail(n, fmt::format("'{}' must hold whole numbers from 1 to 64", r.path_of("cuts")));
      c.cuts.push_back(static_cast<int>(x));
    }
  }
  c.states = read_names(r, "states");
  const auto n = static_cast<Eigen::Index>(c.states.size());
  {
    const YAML::Node b = r.node()["blocks"];
    const auto v = r.numbers("blocks", b && b.IsSequence() ? b.size() : 0);
    int total = 0;
    for (double x : v) {
      if (!(x >= 1 && x <= static_cast<double>(n) && x == std::floor(x)))
        r.fail(b, fmt::format("'{}' must hold whole numbers from 1 to {}", r.path_of("blocks"), n));
      c.blocks.push_back(static_cast<int>(x));
      total += static_cast<int>(x);
    }
    if (total != n) r.fail(b, fmt::format("'{}' must sum to the number of states", r.path_of("blocks")));
  }
  c.T = read_matrix(r, "T");
  if (c.T.rows() != n || c.T.cols() != n) r.fail(r.node()["T"], fmt::format("'{}' must be {} x {}", r.path_of("T"), n, n));
  c.M = read_matrix(r, "M");
  c.c = read_vector(r, "c");
  c.rho = r.number("rho", 0, 1e9);
  c.absorbing = read_vector(r, "absorbing");
  {
    KeyReader b = r.child("bounds");
    c.bounds = Eigen::VectorXd::Zero(n);
    for (Eigen::Index i = 0; i < n; ++i) c.bounds(i) = b.number(c.states[static_cast<std::size_t>(i)], 0, 1e9);
    b.done();
  }
  c.force_share = r.number("force_share", 0, 1e9);
  c.torque_share = r.number("torque_share", 0, 1e9);
  if (r.has("sector")) {
    const std::vector<double> sector = r.numbers("sector", 2);
    if (!(sector[0] >= 1 && sector[1] >= 1 && std::isfinite(sector[0]) && std::isfinite(sector[1])))
      r.fail(r.node()["sector"], fmt::format("'{}' must be two finite factors >= 1 (force, torque)", r.path_of("sector")));
    c.force_sector = sector[0], c.torque_sector = sector[1];
  }
  c.window = r.has("window") && r.flag("window");
  auto whole = [&](const char* key, double lo) {
    const double v = r.number(key, lo, 1e9);
    if (v != std::floor(v)) r.fail(r.node()[key], fmt::format("'{}' must be a whole number", r.path_of(key)));
    return static_cast<int>(v);
  };
  if (law == Law::gathering || c.window) c.periods = whole("periods", 0);
  if (law == Law::gathering) c.admissible_periods = whole("admissible_periods", -1);
  if (c.window) {
    KeyReader t = r.child("transient");
    c.transient = Eigen::VectorXd::Zero(n);
    for (Eigen::Index i = 0; i < n; ++i) c.transient(i) = t.number(c.states[static_cast<std::size_t>(i)], 0, 1e9);
    t.done();
  }
  r.done();
  return c;
}

// a <= b up to a relative tolerance for roundoff across compilers.
bool no_larger(double a, double b) { return a <= b * (1 + 1e-6) + 1e-12; }

}  // namespace

std::string write_gains_file(const control::Gains& g, const CertificateFile& cert, const UncertaintyBox& box) {
  YAML::Emitter out;
  out.SetDoublePrecision(12);
  out << YAML::BeginMap;
  emit_gains(out, g);
  out << YAML::Key << "certificate" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "vehicle" << YAML::Value << cert.vehicle;
  out << YAML::Key << "uncertainty" << YAML::Value << cert.uncertainty;
  out << YAML::Key << "box" << YAML::Value;
  emit_box(out, box);
  out << YAML::Key << "laws" << YAML::Value << YAML::BeginMap;
  for (const LawCertificate& c : cert.laws) emit_law(out, c);
  out << YAML::EndMap << YAML::EndMap << YAML::EndMap;
  // Which laws the certificate holds for, said where a reader of the file looks first.
  std::string held, not_held;
  for (const LawCertificate& c : cert.laws) (c.valid ? held : not_held) += std::string(" ") + law_name(c.law);
  return "# Written by `shoal design synth`: gains with the certificate they were\n"
         "# synthesized with (docs/design.md). `shoal design check` recomputes it.\n"
         "# Certified:" + (held.empty() ? std::string(" none") : held) + ".\n" +
         (not_held.empty() ? std::string() : "# Not certified (the reasons are below):" + not_held + ".\n") +
         std::string(out.c_str()) + "\n";
}

std::optional<CertificateFile> parse_certificate(const std::string& text, const std::string& source) {
  const YAML::Node root = load_yaml_text(text, source);
  if (!root.IsMap() || !root["certificate"]) return std::nullopt;
  KeyReader r(source, root["certificate"], "certificate");
  CertificateFile f;
  r.mark_read("vehicle");
  r.mark_read("uncertainty");
  r.mark_read("box");  // check compares it with the uncertainty file it is given
  if (r.has("box")) f.box_echo = YAML::Dump(r.node()["box"]);
  if (!r.has("vehicle") || !r.has("uncertainty"))
    r.fail(r.node(), "missing key 'certificate.vehicle' or 'certificate.uncertainty'");
  f.vehicle = r.node()["vehicle"].as<std::string>();
  f.uncertainty = r.node()["uncertainty"].as<std::string>();
  KeyReader laws = r.child("laws");
  for (Law l : {Law::path_following, Law::formation, Law::avoidance, Law::gathering})
    f.laws.push_back(read_law(laws.child(law_name(l)), l));
  laws.done();
  r.done();
  return f;
}

std::vector<CheckResult> check_certificates(const control::Gains& g, const UncertaintyBox& box,
                                            const CertificateFile* stored) {
  std::vector<CheckResult> out;
  if (!stored) {
    for (const LawCertificate& c : certify_all(g, box)) {
      CheckResult r;
      r.law = c.law;
      r.ok = c.valid;
      r.why = c.reason;
      r.recomputed = c;
      out.push_back(r);
    }
    return out;
  }
  // What the certificate was made for must be what it is checked against.
  std::string mismatch;
  if (!box.speed.contains(g.nominal_speed))
    mismatch = fmt::format("nominal_speed {} is outside the box's speed range [{}, {}]", g.nominal_speed, box.speed.lo,
                           box.speed.hi);
  else if (stored->box_echo != box_echo(box))
    mismatch = "the box echoed in the certificate differs from the uncertainty file " + box.source;
  auto redo = [&](const SampledModel& model, const LawCertificate& s) {
    SampledModel m;
    try {
      m = with_sector(model, s.force_sector, s.torque_sector);
    } catch (const std::invalid_argument& e) {
      LawCertificate refused;
      refused.law = s.law;
      refused.states = model.states;
      refused.reason = e.what();
      return refused;
    }
    if (s.window) return certify_window(m, s.lift, s.subdivisions);
    return s.lift > 1 ? certify_lifted(m, s.lift, s.subdivisions) : certify_with(m, s.T, s.blocks);
  };
  LawCertificate pf;
  for (const LawCertificate& s : stored->laws) {
    CheckResult r;
    r.law = s.law;
    switch (s.law) {
      case Law::path_following: r.recomputed = pf = redo(path_following_model(g, box), s); break;
      case Law::formation: r.recomputed = redo(formation_model(g, box, pf), s); break;
      case Law::avoidance: r.recomputed = redo(avoidance_model(g, box, pf), s); break;
      case Law::gathering:
        // A stored window certificate is redone with its lift; anything else
        // (a refusal) is certified afresh, and a valid one must then match it
        // in form (below).
        r.recomputed = s.window ? gathering_admission(redo(gathering_model(g, box, pf), s), g, box.measurement)
                                : certify_gathering(g, box, pf);
        break;
    }
    const LawCertificate& c = r.recomputed;
    if (!mismatch.empty()) {
      r.why = mismatch;
    } else if (s.states != c.states) {
      r.why = "the stored states are not the model's (names and order must match)";
    } else if (s.lift > 1 && s.cuts != c.cuts) {
      r.why = "the stored cuts are not the model's";
    } else if (s.law != Law::path_following && !pf.valid) {
      r.why = "the leader's path-following certificate does not hold";
    } else if (!c.valid) {
      r.why = c.reason;
    } else if (!s.valid) {
      r.why = "the stored certificate says it is not valid";
    } else if (s.window != c.window) {
      r.why = fmt::format("the stored certificate is {}a window certificate, the recomputed one is {}",
                          s.window ? "" : "not ", c.window ? "one" : "not");
    } else if (c.force_sector != s.force_sector || c.torque_sector != s.torque_sector) {
      r.why = fmt::format("the recomputed certificate needs a sector bound of {} / {}, stored {} / {}", c.force_sector,
                          c.torque_sector, s.force_sector, s.torque_sector);
    } else if (!no_larger(c.rho, s.rho)) {
      r.why = fmt::format("rho(M) = {:.6g}, stored {:.6g}", c.rho, s.rho);
    } else if (s.law == Law::gathering && c.admissible_periods > s.admissible_periods) {
      r.why = fmt::format("{} periods to the admissible set, stored {}", c.admissible_periods, s.admissible_periods);
    } else if (s.window && c.periods > s.periods) {
      r.why = fmt::format("{} periods to the window set, stored {}", c.periods, s.periods);
    } else {
      r.ok = true;
      for (Eigen::Index i = 0; i < c.bounds.size() && i < s.bounds.size(); ++i)
        if (!no_larger(c.bounds(i), s.bounds(i))) {
          r.ok = false;
          r.why = fmt::format("bound on {} is {:.6g}, stored {:.6g}", c.states[static_cast<std::size_t>(i)],
                              c.bounds(i), s.bounds(i));
          break;
        }
      for (Eigen::Index i = 0; r.ok && s.window && i < c.transient.size() && i < s.transient.size(); ++i)
        if (!no_larger(c.transient(i), s.transient(i))) {
          r.ok = false;
          r.why = fmt::format("transient bound on {} is {:.6g}, stored {:.6g}", c.states[static_cast<std::size_t>(i)],
                              c.transient(i), s.transient(i));
        }
      // A smaller start set would be a weaker claim than the one stored.
      for (Eigen::Index i = 0; r.ok && s.window && i < c.absorbing.size() && i < s.absorbing.size(); ++i)
        if (!no_larger(s.absorbing(i), c.absorbing(i))) {
          r.ok = false;
          r.why = fmt::format("start set on {} is {:.6g}, stored {:.6g}", c.states[static_cast<std::size_t>(i)],
                              c.absorbing(i), s.absorbing(i));
        }
    }
    out.push_back(r);
  }
  return out;
}

}  // namespace shoal::design
