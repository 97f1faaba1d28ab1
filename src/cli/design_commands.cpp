// `shoal design ...`: certified gains (docs/design.md). synth searches gains
// and writes them with their certificate; check recomputes a certificate
// independently of the search; verify runs seeded nonlinear simulations and
// prints the largest observed errors next to the certified bounds.
//
// Exit 3 (cli/exit_codes.h), the report printed first and a one-line reason on
// stderr: synth when the gains it wrote are not certified for every law (the
// file is still written), check when a certificate does not hold or a law is
// not certified, verify when a run exceeds a certified bound, diverges, or a
// law has no certificate to verify.
#include <algorithm>
#include <filesystem>
#include <string>

#include <fmt/format.h>

#include "cli/arguments.h"
#include "cli/commands.h"
#include "cli/exit_codes.h"
#include "cli/output.h"
#include "common/key_reader.h"
#include "common/input_error.h"
#include "design/certificate_io.h"
#include "design/laws.h"
#include "design/synthesis.h"
#include "design/verify.h"
#include "des/model_io.h"
#include "vehicle/params_io.h"

namespace shoal::cli {

namespace {

namespace ds = shoal::design;
using nlohmann::ordered_json;

// The admissible ranges (README, "Certified gains").
constexpr long long kMinEvaluations = 10, kMaxEvaluations = 100000;
constexpr long long kMaxRuns = 1000000;
const Range kDurationRange = Range::closed(1, kMaxDuration);   // s per run
const Range kSettleRange = Range::closed(0, kMaxDuration);     // s, and below --duration

// Files are found in the working folder, then the project's data; the
// defaults are the project's.
struct DesignOptions {
  std::string vehicle = "models/vehicles/paper_auv.yaml";
  std::string uncertainty = "models/uncertainty/paper_auv.yaml";
  std::string start = "models/gains/hand_tuned.yaml";
  std::string gains, out, law = "all", search = "all";
  std::vector<std::string> overrides;  // synth: values of the start file replaced
  std::string evaluations = "400", runs = "200", seed = "1", duration = "300", settle = "150";
  bool json = false;
  bool vehicle_given = false, uncertainty_given = false;
};

// The report is printed; a negative result then exits 3 with a one-line reason.
[[noreturn]] void failed(const std::string& reason) {
  fmt::print(stderr, "shoal: {}\n", reason);
  throw CLI::RuntimeError(kExitFailed);
}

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
  check_output_path("--out", o.out);
  const int evaluations =
      static_cast<int>(parse_integer("--evaluations", o.evaluations, kMinEvaluations, kMaxEvaluations));
  const std::string vehicle_file = resolve_input_path("--vehicle", o.vehicle);
  const std::string box_file = resolve_input_path("--uncertainty", o.uncertainty);
  const std::string start_file = resolve_input_path("--start", o.start);
  const vehicle::Params params = vehicle::load_params(vehicle_file);
  const ds::UncertaintyBox box = ds::load_uncertainty(box_file, params);
  const control::Gains start = control::load_gains_with(start_file, o.overrides);
  ds::SynthesisOptions so;
  so.evaluations = evaluations;
  so.path_following_only = o.search == "path_following";
  ds::SynthesisResult r = ds::synthesize(start, box, so);
  // The certificate names its vehicle and box relative to the gains file, so
  // the three move together (the shipped ones live under models/).
  namespace fs = std::filesystem;
  const fs::path base = fs::absolute(fs::path(o.out)).parent_path();
  const std::string vehicle_ref = fs::relative(fs::absolute(vehicle_file), base).generic_string();
  const std::string box_ref = fs::relative(fs::absolute(box_file), base).generic_string();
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
  des::write_file_atomically(o.out, text);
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
  if (!r.valid) {
    std::string which;
    for (const auto& c : r.certificates) {
      if (!c.valid) which += (which.empty() ? "" : ", ") + std::string(ds::law_name(c.law));
    }
    failed(fmt::format("design synth: the gains written to {} are NOT certified ({}: see the report)", o.out, which));
  }
}

// The stored certificate, and the vehicle and box it names (or the ones given).
struct Loaded {
  control::Gains gains;
  std::optional<ds::CertificateFile> cert;
  vehicle::Params params;
  ds::UncertaintyBox box;
};

Loaded load(const DesignOptions& o, const std::string& gains_file) {
  Loaded l;
  l.gains = control::load_gains(gains_file);
  l.cert = ds::parse_certificate(read_text_file(gains_file, "gains file"), gains_file);
  // A certificate's files are relative to the gains file.
  const std::filesystem::path base = std::filesystem::path(gains_file).parent_path();
  const std::string v = o.vehicle_given || !l.cert ? resolve_input_path("--vehicle", o.vehicle)
                                                   : (base / l.cert->vehicle).string();
  const std::string u = o.uncertainty_given || !l.cert ? resolve_input_path("--uncertainty", o.uncertainty)
                                                       : (base / l.cert->uncertainty).string();
  l.params = vehicle::load_params(v);
  l.box = ds::load_uncertainty(u, l.params);
  return l;
}

void check_command(const DesignOptions& o) {
  const std::string gains_file = resolve_input_path("gains", o.gains);
  const Loaded l = load(o, gains_file);
  const auto results = ds::check_certificates(l.gains, l.box, l.cert ? &*l.cert : nullptr);
  Report rep(o.json);
  rep.line(fmt::format("{}: {}", gains_file,
                       l.cert ? "stored certificate recomputed from the gains, the vehicle and the box"
                              : "no stored certificate: certified from scratch"));
  bool all = true;
  std::string failing;
  ordered_json laws = ordered_json::array();
  for (const auto& r : results) {
    all = all && r.ok;
    if (!r.ok) failing += (failing.empty() ? "" : ", ") + std::string(ds::law_name(r.recomputed.law));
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
  rep.data()["gains"] = gains_file;
  rep.data()["ok"] = all;
  rep.data()["laws"] = laws;
  rep.print();
  if (!all) failed(fmt::format("design check: {}: not certified: {} (see the report)", gains_file, failing));
}

void verify_command(const DesignOptions& o) {
  ds::VerifyOptions vo;
  vo.runs = static_cast<int>(parse_integer("--runs", o.runs, 1, kMaxRuns));
  vo.seed = parse_seed("--seed", o.seed);
  vo.duration = parse_number("--duration", o.duration, kDurationRange, "s");
  vo.settle = parse_number("--settle", o.settle, kSettleRange, "s");
  if (!(vo.settle < vo.duration)) {
    throw InputError("", 0, fmt::format("--settle: must be less than --duration ({:g} s), got {:g} s", vo.duration, vo.settle));
  }
  const std::string gains_file = resolve_input_path("gains", o.gains);
  const Loaded l = load(o, gains_file);
  if (!l.cert) throw InputError(gains_file, 0, "has no certificate to verify (write one with `shoal design synth`)");
  Report rep(o.json);
  rep.line(fmt::format("{}: {} seeded runs per law (seed {}), {:.0f} s each, steady state after {:.0f} s", gains_file,
                       vo.runs, vo.seed, vo.duration, vo.settle));
  bool all = true;
  std::string failing;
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
      failing += (failing.empty() ? "" : ", ") + fmt::format("{} (not certified)", ds::law_name(c.law));
      continue;
    }
    const ds::VerifyReport v = ds::verify(c.law, l.gains, l.box, c, vo);
    all = all && v.passed();
    if (!v.passed()) {
      failing += (failing.empty() ? "" : ", ") +
                 fmt::format("{} ({} exceedances, {} diverged runs)", ds::law_name(c.law), v.exceedances, v.diverged);
    }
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
  rep.data()["gains"] = gains_file;
  rep.data()["passed"] = all;
  rep.data()["laws"] = laws;
  rep.print();
  if (!all) failed(fmt::format("design verify: {}: {} (see the report)", gains_file, failing));
}

}  // namespace

void add_design_commands(CLI::App& app) {
  static DesignOptions o;
  CLI::App* d = app.add_subcommand("design", "certified gains: synthesis, certificate check, Monte Carlo verification");
  d->require_subcommand(1);
  d->footer(kExitCodesHelp);
  auto common = [](CLI::App* c) {
    c->add_option_function<std::string>("--vehicle", [](const std::string& v) { o.vehicle = v, o.vehicle_given = true; },
                                        "vehicle file, found in the working folder, then the project's data (default: "
                                        "the certificate's, else models/vehicles/paper_auv.yaml)")
        ->type_name("FILE");
    c->add_option_function<std::string>(
           "--uncertainty", [](const std::string& v) { o.uncertainty = v, o.uncertainty_given = true; },
           "uncertainty file, found like --vehicle (default: the certificate's, else models/uncertainty/paper_auv.yaml)")
        ->type_name("FILE");
    c->add_flag("--json", o.json, "print the result as JSON");
  };
  CLI::App* s = d->add_subcommand("synth", "search gains minimizing the certified bounds; write them with the certificate");
  common(s);
  s->add_option("--start", o.start,
                "gains file the search starts from (and takes the fixed parameters of), found like --vehicle")
      ->type_name("FILE")
      ->capture_default_str();
  s->add_option("--set", o.overrides,
                "replace a value of the start file, section.key=value (repeatable; e.g. gathering.keep_clear=8)");
  s->add_option("--out", o.out, "gains file to write (written whole, then moved into place)")->type_name("FILE")->required();
  s->add_option("--evaluations", o.evaluations,
                fmt::format("certificate evaluations per law, in [{}, {}]", kMinEvaluations, kMaxEvaluations))
      ->type_name("N")
      ->capture_default_str();
  s->add_option("--search", o.search, "the laws whose gains are searched (the others keep the start file's)")
      ->check(CLI::IsMember({"all", "path_following"}))
      ->capture_default_str();
  s->footer("Exit codes: 0 the gains written are certified for every law; 3 they are written but not certified for "
            "every law (stderr says which); 2 bad input (nothing written); 1 internal error.");
  s->callback([] { synth_command(o); });
  CLI::App* c = d->add_subcommand("check", "recompute a gains file's certificate (or certify it from scratch)");
  common(c);
  c->add_option("gains", o.gains, "gains file, found in the working folder, then the project's data")
      ->type_name("FILE")
      ->required();
  c->footer("Exit codes: 0 every law certified and its stored certificate recomputed; 3 not certified (a law fails, "
            "the stored certificate does not hold or is not the box's; the report is printed, stderr says which); 2 bad "
            "input; 1 internal error.");
  c->callback([] { check_command(o); });
  CLI::App* v = d->add_subcommand("verify", "seeded nonlinear simulations against the certified bounds");
  common(v);
  v->add_option("gains", o.gains, "gains file with a certificate, found like `design check`'s")
      ->type_name("FILE")
      ->required();
  v->add_option("--runs", o.runs, fmt::format("runs per law, in [1, {}]", kMaxRuns))->type_name("N")->capture_default_str();
  v->add_option("--seed", o.seed, "seed of the draws, in [0, 18446744073709551615]")->type_name("N")->capture_default_str();
  v->add_option("--law", o.law, "one law, or all")
      ->check(CLI::IsMember({"all", "path_following", "formation", "avoidance", "gathering"}))
      ->capture_default_str();
  v->add_option("--duration", o.duration, "simulated time per run, in " + admissible(kDurationRange, "s"))
      ->type_name("S")
      ->capture_default_str();
  v->add_option("--settle", o.settle,
                "steady state starts here, in " + admissible(kSettleRange, "s") + " and below --duration")
      ->type_name("S")
      ->capture_default_str();
  v->footer("Exit codes: 0 no run exceeded a certified bound; 3 a bound was exceeded, a run diverged or a law has no "
            "certificate (the report is printed, stderr says which); 2 bad input; 1 internal error.");
  v->callback([] { verify_command(o); });
}

}  // namespace shoal::cli
