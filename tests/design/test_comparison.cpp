// The comparison-system engine against cases whose answer is known, and
// against brute-force worst-case simulation.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include <unsupported/Eigen/MatrixFunctions>

#include "design/comparison.h"
#include "common/key_reader.h"
#include "design/certificate_io.h"
#include "design/laws.h"
#include "common/input_error.h"
#include "vehicle/params_io.h"

namespace shoal::design {
namespace {

// e+ = a e + n, a in [lo, hi], |n| <= 1, no remainder.
SampledModel scalar(double lo, double hi) {
  SampledModel m;
  m.states = {"e"};
  m.params = {{lo, hi}};
  m.nominal = {0.5 * (lo + hi)};
  m.step = [](const std::vector<double>& p, Eigen::MatrixXd& A, Eigen::MatrixXd& E) {
    A = Eigen::MatrixXd::Constant(1, 1, p[0]);
    E = Eigen::MatrixXd::Constant(1, 1, 1.0);
  };
  m.noise = Eigen::VectorXd::Constant(1, 1.0);
  m.remainder = [](const Eigen::VectorXd&) { return Eigen::VectorXd::Zero(1); };
  m.force_row = m.torque_row = Eigen::RowVectorXd::Zero(1);
  return m;
}

TEST(Comparison, ScalarBoundIsTheExactWorstCase) {
  const LawCertificate c = certify(scalar(0.5, 0.7));
  ASSERT_TRUE(c.valid) << c.reason;
  EXPECT_NEAR(c.rho, 0.7, 1e-12);
  // The worst sequence (a = 0.7, n = +1 forever) converges to 1 / 0.3.
  EXPECT_NEAR(c.bounds(0), 1 / 0.3, 1e-5);
  EXPECT_GE(c.bounds(0), 1 / 0.3);
}

// A window certificate from a stated start set reports when its blocks
// enter a target set and stay there: never before the exact worst case
// does (e+ = 0.9 e + 1 from e = 100 stays below 12 from sample 37 on), not
// long after it, and not at all for a target that excludes its window set.
TEST(Comparison, WindowEntryIntoATargetSetIsBoundedByTheWorstCase) {
  SampledModel m = scalar(0.9, 0.9);
  m.start = Eigen::VectorXd::Constant(1, 100.0);
  const int N = 10;
  auto entry = [&](double level) {
    m.target = [level](const Eigen::VectorXd& b) { return b(0) < level; };
    const LawCertificate c = certify_window(m, N, 1);
    EXPECT_TRUE(c.valid) << c.reason;
    EXPECT_GE(c.bounds(0), 10.0);  // 1 / (1 - 0.9), and 0.1 % above it (window.cpp)
    EXPECT_LE(c.bounds(0), 10.011);
    EXPECT_GE(c.transient(0), 100.0);
    return c;
  };
  // The worst sequence: e_k = 0.9^k 100 + (1 - 0.9^k) 10.
  int exact = 0;
  for (int k = 0; k < 1000; ++k)
    if (std::pow(0.9, k) * 100 + (1 - std::pow(0.9, k)) * 10 >= 12) exact = k + 1;
  ASSERT_EQ(exact, 37);
  const LawCertificate inside = entry(12.0);
  EXPECT_GE(inside.admissible_periods, exact);
  EXPECT_LE(inside.admissible_periods, exact + 3 * N);
  EXPECT_LE(inside.admissible_periods, inside.periods);
  EXPECT_EQ(entry(9.0).admissible_periods, -1);   // the window set (10) is not inside
  EXPECT_EQ(entry(1e3).admissible_periods, N);    // the first block already is
  m.target = nullptr;
  EXPECT_EQ(certify_window(m, N, 1).admissible_periods, -1);
  // A start set of the wrong size is refused, not replaced.
  m.start = Eigen::VectorXd::Constant(2, 1.0);
  const LawCertificate wrong = certify_window(m, N, 1);
  EXPECT_FALSE(wrong.valid);
  EXPECT_NE(wrong.reason.find("start set"), std::string::npos) << wrong.reason;
}

// A scalable start set: the certificate enters from the largest share of
// it, on the grid 2^(-i/4), whose transient stays in the remainder's region.
// e+ = 0.9 e + 1 from |e| <= s stays within max(s, 10), so with the region
// |e| <= 60 and the shape 200 the share is 2^(-7/4) = 0.297 (59.5), not
// 2^(-6/4) = 0.354 (70.7).
TEST(Comparison, ScalableStartSetEntersFromItsLargestClosingShare) {
  SampledModel m = scalar(0.9, 0.9);
  m.remainder = [](const Eigen::VectorXd& e) {
    return Eigen::VectorXd::Constant(1, e(0) <= 60 ? 0.0 : std::numeric_limits<double>::infinity());
  };
  m.start = Eigen::VectorXd::Constant(1, 200.0);
  m.start_scalable = true;
  const LawCertificate c = certify_window(m, 10, 1);
  ASSERT_TRUE(c.valid) << c.reason;
  EXPECT_DOUBLE_EQ(c.start_share, std::pow(2.0, -1.75));
  EXPECT_NEAR(c.absorbing(0), 200 * std::pow(2.0, -1.75), 1e-9);
  EXPECT_LE(c.transient(0), 60.0);
  m.start_scalable = false;  // the whole shape as a stated set: refused
  EXPECT_FALSE(certify_window(m, 10, 1).valid);
  // Through certify: only the window forms are tried.
  m.start_scalable = true;
  m.window_lifts = {10, 40};
  const LawCertificate best = certify(m);
  ASSERT_TRUE(best.valid) << best.reason;
  EXPECT_TRUE(best.window);
  EXPECT_DOUBLE_EQ(best.start_share, std::pow(2.0, -1.75));
}

TEST(Comparison, UnstableVertexIsRejected) {
  const LawCertificate c = certify(scalar(0.9, 1.1));
  EXPECT_FALSE(c.valid);
  EXPECT_GE(c.rho, 1.0);
  EXPECT_NE(c.reason.find("rho(M)"), std::string::npos);
}

// A 2-state system with a bilinear parameter dependence, a quadratic
// remainder, and measurement errors: random vertex switching and errors
// (brute force) never leave the certified bounds, and shrinking the box
// never enlarges them.
SampledModel second_order(double width, double noise) {
  SampledModel m;
  m.states = {"x", "v"};
  m.params = {{1 - width, 1 + width}, {1 - width, 1 + width}};
  m.nominal = {1, 1};
  m.step = [](const std::vector<double>& p, Eigen::MatrixXd& A, Eigen::MatrixXd& E) {
    const double h = 0.2, a = p[0], b = p[1];
    A.resize(2, 2);
    A << 1 - 0.1 * a * b, h, -0.4 * a, 1 - 0.5 * b;
    E.resize(2, 1);
    E << 0.1 * a, 0.3 * b;
  };
  m.noise = Eigen::VectorXd::Constant(1, noise);
  m.remainder = [](const Eigen::VectorXd& e) {
    Eigen::VectorXd w(2);
    w << 0.01 * e(0) * e(0), 0.02 * e(0) * e(1);
    return w;
  };
  m.force_row = m.torque_row = Eigen::RowVectorXd::Zero(2);
  m.subsystems = {2};
  return m;
}

TEST(Comparison, BruteForceStaysInsideTheBounds) {
  const SampledModel m = second_order(0.2, 0.05);
  const LawCertificate c = certify(m);
  ASSERT_TRUE(c.valid) << c.reason;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  double seen[2] = {0, 0};
  for (int run = 0; run < 200; ++run) {
    Eigen::Vector2d e = c.edge_point({6.283 * u(rng), 6.283 * u(rng)});
    for (int k = 0; k < 400; ++k) {
      std::vector<double> p = {m.params[0].lo + (m.params[0].hi - m.params[0].lo) * u(rng),
                               m.params[1].lo + (m.params[1].hi - m.params[1].lo) * u(rng)};
      if (run % 2) p = {u(rng) < 0.5 ? m.params[0].lo : m.params[0].hi, u(rng) < 0.5 ? m.params[1].lo : m.params[1].hi};
      Eigen::MatrixXd A, E;
      m.step(p, A, E);
      const double n = (u(rng) < 0.5 ? -1 : 1) * 0.05;
      Eigen::Vector2d w;
      w << 0.01 * e(0) * e(0) * (2 * u(rng) - 1), 0.02 * e(0) * e(1) * (2 * u(rng) - 1);
      e = A * e + E.col(0) * n + w;
      for (int i = 0; i < 2; ++i) seen[i] = std::max(seen[i], std::abs(e(i)));
    }
  }
  for (int i = 0; i < 2; ++i) {
    EXPECT_LE(seen[i], c.bounds(i)) << c.states[static_cast<std::size_t>(i)];
    EXPECT_GT(seen[i], 0.0);
  }
}

// x+ = x + h a sat(u), u = -k (x + n) with a in [0.9, 1.1], h k = 0.5 and
// |n| <= 0.1: a law's saturated loop, its input gain the first parameter.
// Scalar, so every form of the certificate gives the exact worst case:
// unsaturated, |x| <= 0.55 * 0.1 / 0.45 and the feedback reaches
// 2.5 (x + 0.1) = 0.556; under a sector of 2 the gain may fall to 0.45,
// |x| <= 0.055 / 0.225 and the feedback reaches 0.861.
SampledModel saturated_loop(double level) {
  SampledModel m;
  m.states = {"x"};
  m.params = {{0.9, 1.1}};
  m.nominal = {1.0};
  const double hk = 0.5;
  m.step = [=](const std::vector<double>& p, Eigen::MatrixXd& A, Eigen::MatrixXd& E) {
    A = Eigen::MatrixXd::Constant(1, 1, 1 - p[0] * hk);
    E = Eigen::MatrixXd::Constant(1, 1, -p[0] * hk);
  };
  m.noise = Eigen::VectorXd::Constant(1, 0.1);
  m.remainder = [](const Eigen::VectorXd&) { return Eigen::VectorXd::Zero(1); };
  m.force_row = Eigen::RowVectorXd::Constant(1, -2.5);
  m.force_noise = Eigen::RowVectorXd::Constant(1, -2.5);
  m.torque_row = Eigen::RowVectorXd::Zero(1);
  m.force_sat = level;
  m.force_gain = 0;
  return m;
}

TEST(Comparison, SectorBoundCoversSaturationThatIsActive) {
  const double level = 0.5;  // below the unsaturated loop's 0.556
  const LawCertificate plain = certify(saturated_loop(level));
  EXPECT_FALSE(plain.valid);
  EXPECT_NE(plain.reason.find("saturation"), std::string::npos) << plain.reason;
  const SampledModel m = with_sector(saturated_loop(level), 2.0, 1.0);
  EXPECT_DOUBLE_EQ(m.params[0].lo, 0.45);
  EXPECT_DOUBLE_EQ(m.force_sat, 1.0);
  const LawCertificate c = certify(m);
  ASSERT_TRUE(c.valid) << c.reason;
  EXPECT_EQ(c.force_sector, 2.0);
  EXPECT_NEAR(c.bounds(0), 0.055 / 0.225, 1e-4);
  EXPECT_NEAR(c.force_share, 2.5 * (0.055 / 0.225 + 0.1) / 1.0, 1e-3);
  // Brute force with the saturation itself: |x| stays inside the bound,
  // the raw feedback inside its sector, and saturation does occur.
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0, 1);
  double seen = 0, widest = 0;
  int saturated = 0;
  for (int run = 0; run < 200; ++run) {
    double x = (u(rng) < 0.5 ? -1 : 1) * c.bounds(0);
    for (int k = 0; k < 400; ++k) {
      const double a = run % 2 ? (u(rng) < 0.5 ? 0.9 : 1.1) : 0.9 + 0.2 * u(rng);
      const double n = (run % 3 ? (x > 0 ? -0.1 : 0.1) : 0.1 * (2 * u(rng) - 1));  // worst sign, or random
      const double f = -2.5 * (x + n);
      widest = std::max(widest, std::abs(f));
      saturated += std::abs(f) > level;
      x += 0.2 * a * std::clamp(f, -level, level);
      seen = std::max(seen, std::abs(x));
    }
  }
  EXPECT_GT(saturated, 0);
  EXPECT_LE(widest, 2.0 * level);
  EXPECT_LE(seen, c.bounds(0));
  EXPECT_GT(seen, 0.5 * c.bounds(0));
}

TEST(Comparison, SectorBoundNeedsAnInputGainAndAFactorOfAtLeastOne) {
  EXPECT_THROW(with_sector(saturated_loop(1.0), 0.5, 1.0), std::invalid_argument);
  EXPECT_THROW(with_sector(saturated_loop(1.0), 1.0, 2.0), std::invalid_argument);  // no torque gain
  EXPECT_NO_THROW(with_sector(saturated_loop(1.0), 1.0, 1.0));
}

TEST(Comparison, ShrinkingTheBoxNeverEnlargesTheBounds) {
  const LawCertificate wide = certify(second_order(0.2, 0.05));
  ASSERT_TRUE(wide.valid) << wide.reason;
  for (double f : {0.75, 0.5, 0.25, 0.0}) {
    const LawCertificate narrow = certify_with(second_order(0.2 * f, 0.05 * f), wide.T, wide.blocks);
    ASSERT_TRUE(narrow.valid) << narrow.reason;
    for (Eigen::Index i = 0; i < 2; ++i) EXPECT_LE(narrow.bounds(i), wide.bounds(i) * (1 + 1e-9)) << f;
    EXPECT_LE(narrow.rho, wide.rho + 1e-12);
  }
}

TEST(Comparison, NilpotentDiscretizationIsTheMatrixExponential) {
  Eigen::MatrixXd A0 = Eigen::MatrixXd::Zero(3, 3), B0 = Eigen::MatrixXd::Zero(3, 1), Phi, Gam;
  A0(0, 1) = 1.7;
  A0(1, 2) = 1;
  B0(2, 0) = 0.3;
  discretize_nilpotent(A0, B0, 0.2, Phi, Gam);
  Eigen::MatrixXd aug = Eigen::MatrixXd::Zero(4, 4);
  aug.topLeftCorner(3, 3) = A0;
  aug.topRightCorner(3, 1) = B0;
  const Eigen::MatrixXd ex = (aug * 0.2).exp();
  EXPECT_LT((ex.topLeftCorner(3, 3) - Phi).cwiseAbs().maxCoeff(), 1e-14);
  EXPECT_LT((ex.topRightCorner(3, 1) - Gam).cwiseAbs().maxCoeff(), 1e-14);
}

vehicle::Params paper_auv() { return vehicle::load_params(SHOAL_SOURCE_DIR "/models/vehicles/paper_auv.yaml"); }

TEST(Design, DestabilizingPathFollowingGainsAreRejected) {
  control::Gains g = control::load_gains(SHOAL_SOURCE_DIR "/models/gains/hand_tuned.yaml");
  g.path_following.k1 = -g.path_following.k1;  // pushes the vehicle away from its target
  const UncertaintyBox box = load_uncertainty(SHOAL_SOURCE_DIR "/models/uncertainty/paper_auv.yaml", paper_auv());
  const LawCertificate c = certify(path_following_model(g, box));
  EXPECT_FALSE(c.valid);
  EXPECT_GE(c.rho, 1.0);
}

// A stored T that does not fit the model (an empty certificate of a law
// that was never certified, or an edited file) is refused with a reason,
// not used: it once crashed `shoal design check`.
TEST(Design, StoredBasisOfTheWrongSizeIsRefused) {
  const control::Gains g = control::load_gains(SHOAL_SOURCE_DIR "/models/gains/hand_tuned.yaml");
  const UncertaintyBox box = load_uncertainty(SHOAL_SOURCE_DIR "/models/uncertainty/paper_auv.yaml", paper_auv());
  const SampledModel m = path_following_model(g, box);
  const auto n = static_cast<Eigen::Index>(m.states.size());
  for (const auto& [T, blocks] : std::vector<std::pair<Eigen::MatrixXd, std::vector<int>>>{
           {Eigen::MatrixXd(0, 0), {}},
           {Eigen::MatrixXd::Identity(n - 1, n - 1), std::vector<int>(static_cast<std::size_t>(n - 1), 1)},
           {Eigen::MatrixXd::Identity(n, n), {1, 1}},
           {Eigen::MatrixXd::Zero(n, n), std::vector<int>(static_cast<std::size_t>(n), 1)}}) {
    const LawCertificate c = certify_with(m, T, blocks);
    EXPECT_FALSE(c.valid);
    EXPECT_NE(c.reason.find("T is"), std::string::npos) << c.reason;
  }
}

TEST(Design, UncertaintyFileErrorsNameTheKey) {
  const vehicle::Params p = paper_auv();
  const std::string good = read_text_file(SHOAL_SOURCE_DIR "/models/uncertainty/paper_auv.yaml", "x");
  EXPECT_NO_THROW(parse_uncertainty(good, "u.yaml", p));
  auto message = [&](std::string text) {
    try {
      parse_uncertainty(text, "u.yaml", p);
    } catch (const InputError& e) {
      return e.problem();
    }
    return std::string("no error");
  };
  std::string t = good;
  t.replace(t.find("  X_uu: 0.2"), 11, "  X_uu: 1.5");
  EXPECT_NE(message(t).find("coefficients.X_uu"), std::string::npos) << message(t);
  t = good;
  t.replace(t.find("  N_ur: 0.2\n"), 12, "");
  EXPECT_NE(message(t).find("coefficients.N_ur"), std::string::npos) << message(t);
  t = good + "extra: 1\n";
  EXPECT_NE(message(t).find("unknown key 'extra'"), std::string::npos) << message(t);
  t = good;
  t.replace(t.find("speed: [1.4, 1.6]"), 17, "speed: [1.6, 1.4]");
  EXPECT_NE(message(t).find("speed"), std::string::npos) << message(t);
  // formation_start is optional; where stated, every entry is required and checked.
  const std::string start = "formation_start: {ds: 0.2, dtheta: 0.028, dV: 0.0095, dpsi: 0.011, r: 0.0038, v: 0.0043}\n";
  EXPECT_TRUE(parse_uncertainty(good + start, "u.yaml", p).formation_start.stated);
  EXPECT_FALSE(parse_uncertainty(good, "u.yaml", p).formation_start.stated);
  t = good + "formation_start: {ds: -0.2, dtheta: 0.028, dV: 0.0095, dpsi: 0.011, r: 0.0038, v: 0.0043}\n";
  EXPECT_NE(message(t).find("formation_start.ds"), std::string::npos) << message(t);
  t = good + "formation_start: {ds: 0.2, dtheta: 0.028, dV: 0.0095, dpsi: 0.011, r: 0.0038}\n";
  EXPECT_NE(message(t).find("formation_start.v"), std::string::npos) << message(t);
}


}  // namespace
}  // namespace shoal::design

namespace shoal::design {
namespace {

// The reduced box's path-following certificate (its stored form: one period
// with its T, or lifted over its periods): shrinking the box about its
// center never enlarges a bound, and the recomputation from the file gives
// the stored bounds.
TEST(Design, ReducedBoxCertificateBoundsShrinkWithTheBox) {
  const std::string file = SHOAL_SOURCE_DIR "/models/gains/reduced_box.yaml";
  const control::Gains g = control::load_gains(file);
  const auto cert = parse_certificate(read_text_file(file, "gains"), file);
  ASSERT_TRUE(cert.has_value());
  const LawCertificate& stored = cert->laws.front();
  ASSERT_EQ(stored.law, Law::path_following);
  ASSERT_TRUE(stored.valid);
  const UncertaintyBox box =
      load_uncertainty(SHOAL_SOURCE_DIR "/models/uncertainty/paper_auv_reduced.yaml", paper_auv());
  auto redo = [&](const SampledModel& m) {
    if (stored.window) return certify_window(m, stored.lift, stored.subdivisions);
    return stored.lift > 1 ? certify_lifted(m, stored.lift, stored.subdivisions) : certify_with(m, stored.T, stored.blocks);
  };
  const LawCertificate full = redo(path_following_model(g, box));
  ASSERT_TRUE(full.valid) << full.reason;
  for (Eigen::Index i = 0; i < full.bounds.size(); ++i) EXPECT_NEAR(full.bounds(i), stored.bounds(i), 1e-6 * stored.bounds(i));
  for (double f : {0.75, 0.5, 0.25, 0.0}) {
    const LawCertificate c = redo(path_following_model(g, box.scaled(f)));
    ASSERT_TRUE(c.valid) << f << ": " << c.reason;
    EXPECT_LE(c.rho, full.rho + 1e-12) << f;
    for (Eigen::Index i = 0; i < c.bounds.size(); ++i)
      EXPECT_LE(c.bounds(i), full.bounds(i) * (1 + 1e-9)) << f << " " << c.states[static_cast<std::size_t>(i)];
    for (Eigen::Index i = 0; i < c.transient.size(); ++i)
      EXPECT_LE(c.transient(i), full.transient(i) * (1 + 1e-9)) << f << " " << c.states[static_cast<std::size_t>(i)];
  }
}

// The same for the four certificates of the gains `shoal run` uses (on the
// small box), each recomputed in its stored form with the leader's
// certificate of the shrunk box. Gathering starts from the same initial
// offset, which scaling leaves as it is: neither its bounds nor its periods
// to the admissible set may grow. Formation keeping enters from the largest
// share of its start shape that closes, which may grow in a smaller box:
// the shrunk boxes' certificates start from the full box's start set.
TEST(Design, MissionCertificatesShrinkWithTheBox) {
  const std::string file = SHOAL_SOURCE_DIR "/models/gains/mission.yaml";
  const control::Gains g = control::load_gains(file);
  const auto cert = parse_certificate(read_text_file(file, "gains"), file);
  ASSERT_TRUE(cert.has_value());
  ASSERT_EQ(cert->laws.size(), 4u);
  const UncertaintyBox box = load_uncertainty(SHOAL_SOURCE_DIR "/models/uncertainty/paper_auv_small.yaml", paper_auv());
  auto redo = [](const SampledModel& m, const LawCertificate& s) {
    if (s.window) return certify_window(m, s.lift, s.subdivisions);
    return s.lift > 1 ? certify_lifted(m, s.lift, s.subdivisions) : certify_with(m, s.T, s.blocks);
  };
  auto all = [&](const UncertaintyBox& b, const std::vector<LawCertificate>* from) {
    std::vector<LawCertificate> out;
    out.push_back(redo(path_following_model(g, b), cert->laws[0]));
    SampledModel keeping = formation_model(g, b, out[0]);
    if (from) keeping.start = (*from)[1].absorbing, keeping.start_scalable = false;
    out.push_back(redo(keeping, cert->laws[1]));
    out.push_back(redo(avoidance_model(g, b, out[0]), cert->laws[2]));
    out.push_back(gathering_admission(redo(gathering_model(g, b, out[0]), cert->laws[3]), g, b.measurement));
    return out;
  };
  const std::vector<LawCertificate> full = all(box, nullptr);
  for (std::size_t l = 0; l < 4; ++l) {
    ASSERT_TRUE(full[l].valid) << law_name(cert->laws[l].law) << ": " << full[l].reason;
    for (Eigen::Index i = 0; i < full[l].bounds.size(); ++i)
      EXPECT_NEAR(full[l].bounds(i), cert->laws[l].bounds(i), 1e-6 * cert->laws[l].bounds(i));
  }
  EXPECT_GT(full[1].start_share, 0.0);  // formation keeping from a share of its stated start shape
  for (double f : {0.5, 0.0}) {
    const std::vector<LawCertificate> c = all(box.scaled(f), &full);
    for (std::size_t l = 0; l < 4; ++l) {
      SCOPED_TRACE(std::string(law_name(full[l].law)) + " at " + std::to_string(f));
      ASSERT_TRUE(c[l].valid) << c[l].reason;
      for (Eigen::Index i = 0; i < c[l].bounds.size(); ++i)
        EXPECT_LE(c[l].bounds(i), full[l].bounds(i) * (1 + 1e-9)) << c[l].states[static_cast<std::size_t>(i)];
      for (Eigen::Index i = 0; i < c[l].transient.size(); ++i)
        EXPECT_LE(c[l].transient(i), full[l].transient(i) * (1 + 1e-9)) << c[l].states[static_cast<std::size_t>(i)];
      EXPECT_LE(c[l].admissible_periods, full[l].admissible_periods);
    }
    // From the stated shape itself the shrunk box enters from no smaller a share.
    const LawCertificate own = redo(formation_model(g, box.scaled(f), c[0]), cert->laws[1]);
    ASSERT_TRUE(own.valid) << f << ": " << own.reason;
    EXPECT_GE(own.start_share, full[1].start_share) << f;
  }
}

}  // namespace
}  // namespace shoal::design
