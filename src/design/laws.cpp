// Gathering's certificate and certify_all. The laws' models:
// path_following_model.cpp (path following, avoidance in formation),
// formation_model.cpp and gathering_model.cpp.
#include "design/laws.h"

#include <string>

#include <Eigen/Core>
#include <fmt/format.h>

namespace shoal::design {

namespace {

// A refusal with the model's frame (T = I in unit blocks, zero bounds), so
// that it is written and read back like any certificate.
LawCertificate refused(const SampledModel& m, std::string why) {
  const auto n = static_cast<Eigen::Index>(m.states.size());
  LawCertificate c;
  c.law = m.law;
  c.states = m.states;
  c.blocks.assign(m.states.size(), 1);
  c.T = Eigen::MatrixXd::Identity(n, n);
  c.M = Eigen::MatrixXd::Zero(n, n);
  c.c = c.absorbing = c.bounds = Eigen::VectorXd::Zero(n);
  c.reason = std::move(why);
  return c;
}

}  // namespace

LawCertificate certify_gathering(const control::Gains& g, const UncertaintyBox& box, const LawCertificate& pf) {
  const SampledModel m = gathering_model(g, box, pf);
  if (!pf.valid) return refused(m, "needs a valid path-following certificate for the leader");
  // The model holds where the law is linear; a start beyond it (the far
  // approach, with the speed command clamped or the follower across the
  // leader's track) is not covered.
  for (const auto& [i, level] : m.limits) {
    if (m.start(i) >= level) {
      return refused(m, fmt::format(
          "the initial offset ({} m along, {} m across) reaches beyond where the gathering law is linear ('{}' < {:.3g}: "
          "{}); only the approach from within that region is modelled",
          box.gathering_along, box.gathering_across, m.states[static_cast<std::size_t>(i)], level,
          m.states[static_cast<std::size_t>(i)] == "a" ? "the speed command's clamp" : "the slot's side of the leader's track"));
    }
  }
  // The first lift whose window certificate closes from the start set and
  // lies inside the admissible set; else the last one's reason.
  LawCertificate out;
  std::string why;
  for (int N : m.window_lifts) {
    out = gathering_admission(certify_window(m, N, 1), g, box.measurement);
    if (out.valid) return out;
    why += fmt::format("{}over {} periods: {}", why.empty() ? "" : "; ", N, out.reason);
  }
  out.reason = why;
  return out;
}

std::vector<LawCertificate> certify_all(const control::Gains& g, const UncertaintyBox& box) {
  std::vector<LawCertificate> out;
  out.push_back(certify(path_following_model(g, box)));
  const LawCertificate leader = out.front();  // a copy: out grows below
  if (leader.valid) {
    out.push_back(certify(formation_model(g, box, leader)));
    out.push_back(certify(avoidance_model(g, box, leader)));
  } else {
    for (Law l : {Law::formation, Law::avoidance}) {
      LawCertificate c;
      c.law = l;
      c.reason = "needs a valid path-following certificate for the leader";
      out.push_back(c);
    }
  }
  out.push_back(certify_gathering(g, box, leader));
  return out;
}

}  // namespace shoal::design
