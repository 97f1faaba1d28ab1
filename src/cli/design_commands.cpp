// `shoal design ...`: certified gains (docs/design.md). synth searches gains
// and writes them with their certificate; check recomputes a certificate
// independently of the search; verify runs seeded nonlinear simulations and
// prints the largest observed errors next to the certified bounds. check and
// verify exit with 1 when a certificate does not hold.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>

#include <fmt/format.h>

#include "cli/commands.h"
#include "cli/output.h"
#include "common/key_reader.h"
#include "common/input_error.h"
#include "design/certificate_io.h"
#include "design/laws.h"
#include "design/synthesis.h"
#include "design/verify.h"
#include "vehicle/params_io.h"

namespace shoal::cli {

namespace {

namespace ds = shoal::design;
using nlohmann::ordered_json;

struct DesignOptions {
  std::string vehicle = std::string(SHOAL_SOURCE_DIR) + "/models/vehicles/paper_auv.yaml";
  std::string uncertainty = std::string(SHOAL_SOURCE_DIR) + "/models/uncertainty/paper_auv.yaml";
  std::string start = std::string(SHOAL_SOURCE_DIR) + "/models/gains/hand_tuned.yaml";
  std::string gains, out, law = "all", search = "all";
  std::vector<std::string> overrides;  // synth: values of the start file replaced
  int evaluations = 400, runs = 200;
  std::uint64_t seed = 1;
  double duration = 300, settle = 150;
  bool json = false;
  bool vehicle_given = false, uncertainty_given = false;
};

ordered_json law_json(const ds::LawCertificate& c) {
  ordered_json j;
  j["law"] = ds::law_name(c.law);
  j["valid"] = c.valid;
  if (!c.valid) j["reason"] = c.reason;
  j["rho"] = c.rho;
  j["lift"] = c.lift;
  ordered_json b = ordered_json::object();
  for (std::size_t i = 0; i < c.states.size() && static_cast<Eigen::Index>(i) < c.bounds.size(); ++i)
    b[c.states[i]] = c.bounds(static_cast<Eigen::Index>(i));
  j["bounds"] = b;
  j["force_share"] = c.force_share;
  j["torque_share"] = c.torque_share;
  j["sector"] = {c.force_sector, c.torque_sector};  // 1, 1: saturation shown inactive
  if (c.law == ds::Law::gathering || c.window) j["periods"] = c.periods;
  if (c.law == ds::Law::gathering) j["admissible_periods"] = c.admissible_periods;
  if (c.window) {
    j["window"] = true;
    ordered_json t = ordered_json::object();
    for (std::size_t i = 0; i < c.states.size() && static_cast<Eigen::Index>(i) < c.transient.size(); ++i)
      t[c.states[i]] = c.transient(static_cast<Eigen::Index>(i));
    j["transient"] = t;
    ordered_json s = ordered_json::object();  // the start set it enters from
    for (std::size_t i = 0; i < c.states.size() && static_cast<Eigen::Index>(i) < c.absorbing.size(); ++i)
      s[c.states[i]] = c.absorbing(static_cast<Eigen::Index>(i));
    j["start"] = s;
    if (c.start_share > 0) j["start_share"] = c.start_share;
  }
  return j;
}

std::string law_line(const ds::LawCertificate& c) {
  std::string s = fmt::format("{:<15} {}  rho(M) {:.4f} (one step = {} periods)", ds::law_name(c.law),
                              c.valid ? "certified" : "NOT certified", c.rho, c.lift);
  if (!c.valid) return s + ": " + c.reason;
  s += "; bounds:";
  for (std::size_t i = 0; i < c.states.size(); ++i) s += fmt::format(" {} {:.4g}", c.states[i], c.bounds(static_cast<Eigen::Index>(i)));
  if (c.force_sector != 1 || c.torque_sector != 1)
    s += fmt::format("; raw feedback at most {:.0f} % / {:.0f} % of F_s / G_s: saturation may be active, covered by a "
                     "sector bound of {} / {}",
                     100 * c.force_share * c.force_sector, 100 * c.torque_share * c.torque_sector, c.force_sector,
                     c.torque_sector);
  else
    s += fmt::format("; feedback at most {:.0f} % / {:.0f} % of F_s / G_s", 100 * c.force_share, 100 * c.torque_share);
  if (c.law == ds::Law::gathering) s += fmt::format("; admissible set within {} periods", c.admissible_periods);
  if (c.window) {
    s += fmt::format("; window form: the bounds hold once {} consecutive samples are within them, reached within {} "
                     "periods from the start set{}; meanwhile within:",
                     c.lift + 1, c.periods,
                     c.start_share > 0 ? fmt::format(" ({:.3g} of the stated formation_start)", c.start_share) : "");
    for (std::size_t i = 0; i < c.states.size(); ++i)
      s += fmt::format(" {} {:.4g}", c.states[i], c.transient(static_cast<Eigen::Index>(i)));
  }
  if (std::any_of(c.cuts.begin(), c.cuts.end(), [](int k) { return k > 1; }))
    s += "; a union over parameter pieces: holds while the parameters stay in one piece (constant curvature)";
  return s;
}

void synth_command(const DesignOptions& o) {
  const vehicle::Params params = vehicle::load_params(o.vehicle);
  const ds::UncertaintyBox box = ds::load_uncertainty(o.uncertainty, params);
  const control::Gains start = control::load_gains_with(o.start, o.overrides);
  ds::SynthesisOptions so;
  so.evaluations = o.evaluations;
  so.path_following_only = o.search == "path_following";
  ds::SynthesisResult r = ds::synthesize(start, box, so);
  // The certificate names its vehicle and box relative to the gains file, so
  // the three move together (the shipped ones live under models/).
  namespace fs = std::filesystem;
  const fs::path base = fs::absolute(fs::path(o.out)).parent_path();
  const std::string vehicle_ref = fs::relative(fs::absolute(o.vehicle), base).generic_string();
  const std::string box_ref = fs::relative(fs::absolute(o.uncertainty), base).generic_string();
  // The file holds the gains to 12 digits: certify what it holds, so that
  // `shoal design check` recomputes exactly this certificate.
  r.gains = control::parse_gains(ds::write_gains_file(r.gains, {vehicle_ref, box_ref, r.certificates, {}}, box), o.out);
  r.gains.source = o.out;
  r.certificates = ds::certify_all(r.gains, box);
  r.valid = std::all_of(r.certificates.begin(), r.certificates.end(), [](const auto& c) { return c.valid; });
  r.gains.certified = r.valid;
  ds::CertificateFile file{vehicle_ref, box_ref, r.certificates, {}};
  const std::string text = ds::write_gains_file(r.gains, file, box);
  // Written whole to a temporary, then moved: no partial gains file.
  const std::string tmp = o.out + ".tmp";
  {
    std::ofstream f(tmp);
    if (!f || !(f << text) || !f.flush()) throw InputError(o.out, 0, "cannot write");
  }
  std::error_code ec;
  std::filesystem::rename(tmp, o.out, ec);
  if (ec) throw InputError(o.out, 0, "cannot write: " + ec.message());
  Report rep(o.json);
  rep.line(fmt::format("gains written to {} ({})", o.out, r.valid ? "certified" : "NOT certified"));
  rep.line(fmt::format("path-following poles (1/s): surge {:.3f} {:.3f}, yaw {:.3f} {:.3f} {:.3f}", r.path_poles[0],
                       r.path_poles[1], r.path_poles[2], r.path_poles[3], r.path_poles[4]));
  ordered_json laws = ordered_json::array();
  for (const auto& c : r.certificates) {
    rep.line(law_line(c));
    laws.push_back(law_json(c));
  }
  rep.data()["out"] = o.out;
  rep.data()["certified"] = r.valid;
  rep.data()["laws"] = laws;
  rep.print();
  if (!r.valid) throw CLI::RuntimeError(1);
}

// The stored certificate, and the vehicle and box it names (or the ones given).
struct Loaded {
  control::Gains gains;
  std::optional<ds::CertificateFile> cert;
  vehicle::Params params;
  ds::UncertaintyBox box;
};

Loaded load(const DesignOptions& o) {
  Loaded l;
  l.gains = control::load_gains(o.gains);
  l.cert = ds::parse_certificate(read_text_file(o.gains, "gains file"), o.gains);
  // A certificate's files are relative to the gains file.
  const std::filesystem::path base = std::filesystem::path(o.gains).parent_path();
  const std::string v = o.vehicle_given || !l.cert ? o.vehicle : (base / l.cert->vehicle).string();
  const std::string u = o.uncertainty_given || !l.cert ? o.uncertainty : (base / l.cert->uncertainty).string();
  l.params = vehicle::load_params(v);
  l.box = ds::load_uncertainty(u, l.params);
  return l;
}

void check_command(const DesignOptions& o) {
  const Loaded l = load(o);
  const auto results = ds::check_certificates(l.gains, l.box, l.cert ? &*l.cert : nullptr);
  Report rep(o.json);
  rep.line(fmt::format("{}: {}", o.gains,
                       l.cert ? "stored certificate recomputed from the gains, the vehicle and the box"
                              : "no stored certificate: certified from scratch"));
  bool all = true;
  ordered_json laws = ordered_json::array();
  for (const auto& r : results) {
    all = all && r.ok;
    // Why it fails, when that is not already the recomputed certificate's own reason
    // (a box that is not the certificate's, a bound above the stored one).
    const bool own_reason = !r.recomputed.valid && r.why == r.recomputed.reason;
    rep.line(fmt::format("{} {}", r.ok ? "OK  " : "FAIL", law_line(r.recomputed)) +
             (r.ok || own_reason ? "" : " -- " + r.why));
    ordered_json j = law_json(r.recomputed);
    j["ok"] = r.ok;
    if (!r.ok) j["why"] = r.why;
    laws.push_back(j);
  }
  rep.data()["gains"] = o.gains;
  rep.data()["ok"] = all;
  rep.data()["laws"] = laws;
  rep.print();
  if (!all) throw CLI::RuntimeError(1);
}

void verify_command(const DesignOptions& o) {
  const Loaded l = load(o);
  if (!l.cert) throw InputError(o.gains, 0, "has no certificate to verify (write one with `shoal design synth`)");
  ds::VerifyOptions vo;
  vo.runs = o.runs;
  vo.seed = o.seed;
  vo.duration = o.duration;
  vo.settle = o.settle;
  if (!(o.settle < o.duration)) throw InputError("", 0, "--settle must be less than --duration");
  Report rep(o.json);
  rep.line(fmt::format("{}: {} seeded runs per law (seed {}), {:.0f} s each, steady state after {:.0f} s", o.gains,
                       o.runs, o.seed, o.duration, o.settle));
  bool all = true;
  ordered_json laws = ordered_json::array();
  for (const ds::LawCertificate& c : l.cert->laws) {
    if (o.law != "all" && o.law != ds::law_name(c.law)) continue;
    ordered_json j;
    j["law"] = ds::law_name(c.law);
    if (!c.valid) {
      rep.line(fmt::format("{}: not certified, nothing to verify", ds::law_name(c.law)));
      j["certified"] = false;
      laws.push_back(j);
      all = false;
      continue;
    }
    const ds::VerifyReport v = ds::verify(c.law, l.gains, l.box, c, vo);
    all = all && v.passed();
    rep.line(fmt::format("{}: {} ({} exceedances, {} diverged runs, {:.1f} % of periods saturated)",
                         ds::law_name(c.law), v.passed() ? "no bound exceeded" : "FAILED", v.exceedances, v.diverged,
                         100 * v.saturated_share));
    if (c.window) {
      rep.line(fmt::format("  window certificate: steady state from {:.0f} s (the later of --settle and its entry "
                           "time, {} periods = {:.0f} s), runs of {:.0f} s; the rows 'from t=0' are its transient bound",
                           v.settle, c.periods, c.periods * l.gains.h, v.duration));
      j["settle"] = v.settle;
      j["duration"] = v.duration;
    }
    ordered_json vars = ordered_json::array();
    for (const auto& x : v.variables) {
      rep.line(fmt::format("  {:<16} observed {:<10.4g} certified {:<10.4g} observed/certified {:.3f}{}", x.name,
                           x.observed, x.certified, x.ratio(), x.exceeded() ? "  EXCEEDED" : ""));
      vars.push_back({{"name", x.name}, {"observed", x.observed}, {"certified", x.certified}, {"ratio", x.ratio()}});
    }
    j["passed"] = v.passed();
    j["exceedances"] = v.exceedances;
    j["variables"] = vars;
    laws.push_back(j);
  }
  rep.data()["gains"] = o.gains;
  rep.data()["passed"] = all;
  rep.data()["laws"] = laws;
  rep.print();
  if (!all) throw CLI::RuntimeError(1);
}

}  // namespace

void add_design_commands(CLI::App& app) {
  static DesignOptions o;
  CLI::App* d = app.add_subcommand("design", "certified gains: synthesis, certificate check, Monte Carlo verification");
  d->require_subcommand(1);
  auto common = [](CLI::App* c) {
    c->add_option_function<std::string>("--vehicle", [](const std::string& v) { o.vehicle = v, o.vehicle_given = true; },
                                        "vehicle file (default: the certificate's, else models/vehicles/paper_auv.yaml)")
        ->check(CLI::ExistingFile);
    c->add_option_function<std::string>(
           "--uncertainty", [](const std::string& v) { o.uncertainty = v, o.uncertainty_given = true; },
           "uncertainty file (default: the certificate's, else models/uncertainty/paper_auv.yaml)")
        ->check(CLI::ExistingFile);
    c->add_flag("--json", o.json, "print the result as JSON");
  };
  CLI::App* s = d->add_subcommand("synth", "search gains minimizing the certified bounds; write them with the certificate");
  common(s);
  s->add_option("--start", o.start, "gains file the search starts from (and takes the fixed parameters of)")
      ->check(CLI::ExistingFile);
  s->add_option("--set", o.overrides,
                "replace a value of the start file, section.key=value (repeatable; e.g. gathering.keep_clear=8)");
  s->add_option("--out", o.out, "gains file to write")->required();
  s->add_option("--evaluations", o.evaluations, "certificate evaluations per law")->check(CLI::Range(10, 100000));
  s->add_option("--search", o.search, "the laws whose gains are searched (the others keep the start file's)")
      ->check(CLI::IsMember({"all", "path_following"}));
  s->callback([] { synth_command(o); });
  CLI::App* c = d->add_subcommand("check", "recompute a gains file's certificate (or certify it from scratch)");
  common(c);
  c->add_option("gains", o.gains, "gains file")->required()->check(CLI::ExistingFile);
  c->callback([] { check_command(o); });
  CLI::App* v = d->add_subcommand("verify", "seeded nonlinear simulations against the certified bounds");
  common(v);
  v->add_option("gains", o.gains, "gains file with a certificate")->required()->check(CLI::ExistingFile);
  v->add_option("--runs", o.runs, "runs per law")->check(CLI::Range(1, 1000000));
  v->add_option("--seed", o.seed, "seed of the draws");
  v->add_option("--law", o.law, "one law, or all")
      ->check(CLI::IsMember({"all", "path_following", "formation", "avoidance", "gathering"}));
  v->add_option("--duration", o.duration, "simulated seconds per run")->check(CLI::PositiveNumber);
  v->add_option("--settle", o.settle, "steady state starts here (s)")->check(CLI::NonNegativeNumber);
  v->callback([] { verify_command(o); });
}

}  // namespace shoal::cli
