// The path-following model against the plant it stands for (and, below,
// the formation-keeping and gathering models against theirs). From random
// errors inside (half) the shipped certificate's bounds, one period of the
// law and the nonlinear vehicle on a straight lane lands where the model's
// linear part says, within the model's own remainder bound: a brute-force
// check of A (its signs, the sway coupling, the feedforward's memory) and of
// the remainder's coverage, at the nominal vehicle and at box corners.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "control/avoidance.h"
#include "control/formation.h"
#include "control/gathering.h"
#include "control/saturation.h"
#include "control/gains.h"
#include "control/path_following.h"
#include "design/laws.h"
#include "guidance/path.h"
#include "vehicle/integrator.h"
#include "vehicle/params_io.h"

namespace shoal::design {
namespace {

const std::string kRoot = SHOAL_SOURCE_DIR;

// Certificate coordinates (path_following_model) of a vehicle state on a
// straight lane along +x, for a law whose target is at s and whose kept
// beta' is `kept` (c = 0: no steady-turn offset).
Eigen::VectorXd coordinates(const vehicle::Params& model, const guidance::Path& lane, const vehicle::State& x,
                            double s, double V, double V_center, double kept) {
  const double q_r = model.m_ur() / model.m_v(), q_v = -model.Y_uv / model.m_v();
  const control::PathErrors e = control::path_errors(model, lane, x, s, V, 0.0);
  Eigen::VectorXd out(7);
  out << e.s1, x.u - V, e.y1, x.psi + x.v / V_center, (1 - q_r) * x.r - q_v * x.v, x.v,
      -q_r * x.r - q_v * x.v - kept;
  return out;
}

// One model test's tally: from a start x0, the plant's state `got` after
// one period lies within the model's remainder of its linear prediction,
// state by state; the worst observed / remainder ratios are kept, and where
// `counts`, how far the states moved and how much of it the linear part
// missed.
struct Tally {
  explicit Tally(Eigen::Index n)
      : worst_ratio(Eigen::VectorXd::Zero(n)), moved(Eigen::VectorXd::Zero(n)), missed(Eigen::VectorXd::Zero(n)) {}

  void add(const SampledModel& m, const Eigen::VectorXd& x0, const Eigen::VectorXd& got,
           const Eigen::VectorXd& predicted, bool counts, const std::string& where) {
    const Eigen::VectorXd off = (got - predicted).cwiseAbs();
    const Eigen::VectorXd w = m.remainder(x0.cwiseAbs());
    ASSERT_TRUE(w.allFinite()) << where;
    for (Eigen::Index i = 0; i < off.size(); ++i) {
      EXPECT_LE(off(i), w(i) + 1e-12) << m.states[static_cast<std::size_t>(i)] << " " << where;
      worst_ratio(i) = std::max(worst_ratio(i), off(i) / std::max(w(i), 1e-300));
    }
    if (counts) {
      moved += (got - x0).cwiseAbs();
      missed += off;
    }
  }

  // The linear part carries the motion: what it misses (the nonlinear terms)
  // is a small share of how far the errors move in a period. Prints the
  // figures next to the worst observed / remainder ratios.
  void expect_linear_part_carries_the_motion(const std::string& law, const std::vector<std::string>& states,
                                             double share = 0.02) const {
    const auto n = static_cast<Eigen::Index>(states.size());
    for (Eigen::Index i = 0; i < n; ++i) EXPECT_LT(missed(i), share * moved(i)) << law << " " << states[std::size_t(i)];
    std::printf("%s, observed / remainder bound, worst per state:", law.c_str());
    for (Eigen::Index i = 0; i < n; ++i) std::printf(" %s %.3f", states[std::size_t(i)].c_str(), worst_ratio(i));
    std::printf("\n%s, missed / moved:", law.c_str());
    for (Eigen::Index i = 0; i < n; ++i) std::printf(" %.4f", missed(i) / moved(i));
    std::printf("\n");
  }

  Eigen::VectorXd worst_ratio, moved, missed;
};

// A shipped gains file, the paper's vehicle, an uncertainty box and the
// leader's path-following certificate on it: what the followers' models take.
struct Setting {
  control::Gains g;
  vehicle::Params nominal;
  UncertaintyBox box;
  LawCertificate leader;
  Setting(const std::string& gains, const std::string& uncertainty)
      : g(control::load_gains(kRoot + "/models/gains/" + gains)),
        nominal(vehicle::load_params(kRoot + "/models/vehicles/paper_auv.yaml")),
        box(load_uncertainty(kRoot + "/models/uncertainty/" + uncertainty, nominal)),
        leader(certify(path_following_model(g, box))) {}
};

TEST(SwayModel, OnePeriodOfThePlantLiesWithinTheRemainderOfTheLinearPrediction) {
  const control::Gains g = control::load_gains(kRoot + "/models/gains/reduced_box.yaml");
  const vehicle::Params nominal = vehicle::load_params(kRoot + "/models/vehicles/paper_auv.yaml");
  const UncertaintyBox box = load_uncertainty(kRoot + "/models/uncertainty/paper_auv_reduced.yaml", nominal);
  const SampledModel m = path_following_model(g, box);
  const LawCertificate cert = certify(m);
  ASSERT_TRUE(cert.valid) << cert.reason;
  const double V = g.nominal_speed, V_center = box.speed.mid(), h = g.h;
  const double q_r = nominal.m_ur() / nominal.m_v(), q_v = -nominal.Y_uv / nominal.m_v();
  const guidance::Path lane = guidance::Path::through({{0, 0}, {500, 0}, {1000, 0}});
  const double s0 = 100;

  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  Tally tally(7);
  for (std::uint64_t corner : {std::uint64_t{0}, std::uint64_t{0x1555}, std::uint64_t{0x0aaa}, ~std::uint64_t{0}}) {
    const vehicle::Params plant = corner == 0 ? nominal : box.corner(corner);
    const vehicle::Integrator integrator(plant);
    // The model's map at this plant's input gains (the rest is in the remainder).
    Eigen::MatrixXd A, E;
    m.step({1 / plant.m_u(), 1 / plant.m_r(), V, 0.0}, A, E);
    for (int draw = 0; draw < 100; ++draw) {
      Eigen::VectorXd x0(7);
      for (int i = 0; i < 7; ++i) x0(i) = 0.5 * cert.bounds(i) * unit(rng);
      // The vehicle state with these coordinates, and the law resumed with
      // the kept beta' they say (the held force: the feedforward, u' = 0).
      vehicle::State x;
      x.x = s0 + x0(0);
      x.y = x0(2);
      x.v = x0(5);
      x.psi = x0(3) - x.v / V_center;
      x.u = V + x0(1);
      x.r = (x0(4) + q_v * x.v) / (1 - q_r);
      const double kept = -q_r * x.r - q_v * x.v - x0(6);
      control::PathFollower law(nominal, g, &lane, s0);
      law.set_nominal_speed(V);
      const double held = vehicle::d_u(nominal, x.u, x.v);
      law.resume(held, kept);
      ASSERT_LT((coordinates(nominal, lane, x, s0, V, V_center, kept) - x0).cwiseAbs().maxCoeff(), 1e-9);
      // The law's beta' at this sample: what it keeps for the next.
      double beta_rate = 0;
      (void)control::path_errors(nominal, lane, x, s0, V, held, &beta_rate);
      const control::Command c = law.update(x, {});
      const vehicle::State x1 = integrator.advance(x, c.input, h);
      const Eigen::VectorXd got = coordinates(nominal, lane, x1, law.target_s(), V, V_center, beta_rate);
      // (At a corner the coefficients' mismatch is a real disturbance: only the nominal plant's motion counts.)
      tally.add(m, x0, got, A * x0, corner == 0, "corner " + std::to_string(corner) + " draw " + std::to_string(draw));
    }
  }
  tally.expect_linear_part_carries_the_motion("path following", m.states);
}


// The same for avoidance in formation on a straight detour 10 m beside the
// leader's lane, the leader running straight at u_d (its errors zero, inside
// what its certificate allows): the model's ds row (geo times s1's change),
// the target's pacing and k6 ds against one period of the avoider and the
// plant. Avoidance does not certify, so the starts are drawn in hand-picked
// bounds.
TEST(SwayModel, OnePeriodOfTheAvoiderLiesWithinTheRemainderOfTheLinearPrediction) {
  const Setting setting("reduced_box.yaml", "paper_auv_reduced.yaml");
  const auto& [g, nominal, box, leader] = setting;
  ASSERT_TRUE(leader.valid) << leader.reason;
  const SampledModel m = avoidance_model(g, box, leader);
  ASSERT_EQ(m.states.size(), 8u);
  const double V = g.nominal_speed, V_center = box.speed.mid(), h = g.h;
  const double q_r = nominal.m_ur() / nominal.m_v(), q_v = -nominal.Y_uv / nominal.m_v();
  const control::Slot slot = control::Slot::left();
  const double L0 = -slot.distance * std::sin(slot.bearing), s_star = slot.distance;  // 10 m abeam
  const guidance::Path detour = guidance::Path::through({{0, L0}, {1000, L0}, {2000, L0}});
  const vehicle::Integrator integrator(nominal);
  auto along_part = [&](double along) { return std::hypot(along, L0) - s_star; };

  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const double pick[8] = {0.05, 0.005, 0.05, 0.005, 0.005, 0.005, 0.002, 0.1};
  Tally tally(8);
  for (int draw = 0; draw < 200; ++draw) {
    Eigen::VectorXd x0(8);
    for (int i = 0; i < 8; ++i) x0(i) = pick[i] * unit(rng);
    vehicle::State xl;
    xl.x = 300, xl.u = V;
    const double along = std::sqrt(std::pow(s_star + x0(7), 2) - L0 * L0);
    vehicle::State x;
    x.x = xl.x - along;
    x.y = L0 + x0(2);
    x.v = x0(5);
    x.psi = x0(3) - x.v / V_center;
    x.u = V + x0(1);
    x.r = (x0(4) + q_v * x.v) / (1 - q_r);
    const double kept = -q_r * x.r - q_v * x.v - x0(6);
    control::FormationAvoider avoider(nominal, g, &detour, x.x - x0(0), s_star);
    const double held = vehicle::d_u(nominal, x.u, x.v);
    avoider.resume(held, kept);
    double beta_rate = 0;
    (void)control::path_errors(nominal, detour, x, x.x - x0(0), V, held, &beta_rate);
    const control::Command c = avoider.update(xl, x, V, {});
    vehicle::Input leader_in;
    leader_in.F = vehicle::d_u(nominal, xl.u, 0);
    const vehicle::State xl1 = integrator.advance(xl, leader_in, h);
    const vehicle::State x1 = integrator.advance(x, c.input, h);
    const control::PathErrors e1 =
        control::path_errors(nominal, detour, x1, avoider.law().target_s(), avoider.law().nominal_speed(), 0.0);
    Eigen::VectorXd got(8);
    got << e1.s1, x1.u - V, e1.y1, x1.psi + x1.v / V_center, (1 - q_r) * x1.r - q_v * x1.v, x1.v,
        -q_r * x1.r - q_v * x1.v - beta_rate, along_part(xl1.x - x1.x);
    // The model at this plant and this point's line of sight.
    Eigen::MatrixXd A, E;
    m.step({1 / nominal.m_u(), 1 / nominal.m_r(), V, along / (s_star + x0(7)), L0 / (s_star + x0(7))}, A, E);
    tally.add(m, x0, got, A * x0, true, "draw " + std::to_string(draw));
  }
  tally.expect_linear_part_carries_the_motion("avoidance", m.states);
}


// The same for formation keeping on the small box, where it is certified:
// the leader straight on, its speed and course errors drawn inside its
// certificate's bounds (the model's held disturbances), the follower at the slot
// with errors drawn inside half the certificate's bounds, the keeper
// resumed with its observers and the held force and torque the state says,
// the nominal speed at the ends and the center of the box's range. One
// period of mu samples on the plant (nominal and box corners) against the
// model's prediction A x.
TEST(SwayModel, OnePeriodOfTheKeeperLiesWithinTheRemainderOfTheLinearPrediction) {
  const Setting setting("mission.yaml", "paper_auv_small.yaml");
  const auto& [g, nominal, box, leader] = setting;
  ASSERT_TRUE(leader.valid) << leader.reason;
  const SampledModel m = formation_model(g, box, leader);
  const LawCertificate cert = certify(m);
  ASSERT_TRUE(cert.valid) << cert.reason;
  const auto n = static_cast<Eigen::Index>(m.states.size());
  ASSERT_EQ(n, 10);
  const double h = g.h;
  const int mu = g.formation.mu;
  const control::Slot slot = control::Slot::left();
  // The line of sight from leader to follower in the follower's course frame.
  const double phi = std::atan2(-slot.distance * std::sin(slot.bearing), -slot.distance * std::cos(slot.bearing));
  const double cphi = std::cos(phi), sphi = std::sin(phi);
  const vehicle::Integrator leader_plant(nominal);

  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  Tally tally(n);
  for (std::uint64_t corner : {std::uint64_t{0}, std::uint64_t{0x1555}, std::uint64_t{0x0aaa}, ~std::uint64_t{0}}) {
    const vehicle::Params plant = corner == 0 ? nominal : box.corner(corner);
    const vehicle::Integrator follower_plant(plant);
    Eigen::MatrixXd A, E;
    m.step({1 / plant.m_u(), 1 / plant.m_r()}, A, E);
    for (int draw = 0; draw < 100; ++draw) {
      // The nominal speed at both ends of the box's range and at its center.
      const double V = draw % 3 == 0 ? box.speed.lo : draw % 3 == 1 ? box.speed.hi : box.speed.mid();
      Eigen::VectorXd x0(n);
      for (Eigen::Index i = 0; i < n; ++i) x0(i) = 0.5 * cert.bounds(i) * unit(rng);
      // The leader straight on, with a speed and course error inside what
      // its certificate allows at any sample (held: its feedforward only).
      const double du_l = leader.bound_from_start("du") * unit(rng), psi_l = leader.bound_from_start("psi") * unit(rng);
      vehicle::State xl;
      xl.x = 300, xl.u = V + du_l, xl.psi = psi_l;
      vehicle::State xf;
      const double s = slot.distance + x0(0), theta = slot.bearing + x0(2), course = x0(3);
      xf.x = xl.x - s * std::cos(theta + course);
      xf.y = xl.y - s * std::sin(theta + course);
      xf.u = V + x0(1);
      xf.r = x0(4);
      xf.v = x0(5);
      xf.psi = course - control::side_slip(xf.u, xf.v);
      control::FormationKeeper keeper(nominal, g, slot);
      keeper.resume(x0(8), x0(9));
      vehicle::Input in, leader_in;
      in.F = vehicle::d_u(nominal, xf.u, xf.v) + x0(6);
      in.G = vehicle::d_r(nominal, xf.u, xf.v, xf.r) + x0(7);
      leader_in.F = vehicle::d_u(nominal, xl.u, 0);
      for (int nu = 0; nu < mu; ++nu) {
        xl = leader_plant.advance(xl, leader_in, h / mu);
        xf = follower_plant.advance(xf, in, h / mu);
        const control::RelativePose rp = control::relative_pose(xl, xf);
        keeper.observe(rp.s, rp.theta);
      }
      const control::Command c = keeper.update(xf);
      ASSERT_FALSE(c.saturated);
      const control::RelativePose rp = control::relative_pose(xl, xf);
      Eigen::VectorXd got(n);
      got << rp.s - slot.distance, xf.u - V, control::modulo_pi(rp.theta - slot.bearing),
          xf.psi + control::side_slip(xf.u, xf.v), xf.r, xf.v, c.feedback_force, c.feedback_torque,
          keeper.distance_observer(), keeper.bearing_observer();
      // Its errors enter as the held disturbances of ds' and dtheta': the
      // relative velocity's parts along and across the line of sight.
      Eigen::VectorXd noise = Eigen::VectorXd::Zero(E.cols());
      noise(2 * mu) = -(cphi * du_l + V * sphi * psi_l);
      noise(2 * mu + 1) = -(-sphi * du_l + V * cphi * psi_l) / slot.distance;
      tally.add(m, x0, got, A * x0 + E * noise, corner == 0, "corner " + std::to_string(corner) + " draw " + std::to_string(draw));
    }
  }
  tally.expect_linear_part_carries_the_motion("formation keeping", m.states);
}

// Gathering's model (gathering_model.cpp) against the Gatherer on the
// plant: from offsets and motions inside 0.3 of the certificate's transient
// bounds (where the law's approach runs; all of them at once, with signs at
// random, would saturate the torque), one period lands within the remainder
// of the linear prediction. The leader goes on with a speed and course
// error on its feedforward, and every other start turns with the follower's
// navigation errors at their bounds (the model's noise columns, the
// leader's course-rate terms among them); the law keeps clear of its leader
// as in a mission.
TEST(SwayModel, OnePeriodOfTheGathererLiesWithinTheRemainderOfTheLinearPrediction) {
  const Setting setting("mission.yaml", "paper_auv_small.yaml");
  const auto& [g, nominal, box, leader] = setting;
  ASSERT_TRUE(leader.valid) << leader.reason;
  const SampledModel m = gathering_model(g, box, leader);
  const LawCertificate cert = certify_gathering(g, box, leader);
  ASSERT_TRUE(cert.valid) << cert.reason;
  const auto n = static_cast<Eigen::Index>(m.states.size());
  ASSERT_EQ(n, 6);
  const double h = g.h;
  const control::Slot slot = control::Slot::left();
  const vehicle::Integrator leader_plant(nominal);

  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  Tally tally(n);
  for (std::uint64_t corner : {std::uint64_t{0}, std::uint64_t{0x1555}, std::uint64_t{0x0aaa}, ~std::uint64_t{0}}) {
    const vehicle::Params plant = corner == 0 ? nominal : box.corner(corner);
    const vehicle::Integrator follower_plant(plant);
    Eigen::MatrixXd A, E;
    m.step({1 / plant.m_u(), 1 / plant.m_r()}, A, E);
    for (int draw = 0; draw < 100; ++draw) {
      const double V = draw % 3 == 0 ? box.speed.lo : draw % 3 == 1 ? box.speed.hi : box.speed.mid();
      // Every other draw the leader turns (at 0.9 of the model's bound on
      // its course rate) and the follower reads its state with errors at
      // their bounds, of random signs; from small offsets (a hundredth of
      // the transient bounds), where the remainder is small against them.
      const bool disturbed = draw % 2 == 1;
      Eigen::VectorXd x0(n);
      for (Eigen::Index i = 0; i < n; ++i) x0(i) = (disturbed ? 0.01 : 0.3) * cert.transient(i) * unit(rng);
      const double du_l = leader.bound_from_start("du") * unit(rng), psi_l = leader.bound_from_start("psi") * unit(rng);
      vehicle::State xl;
      xl.x = 300, xl.u = V + du_l, xl.psi = psi_l;
      if (disturbed) xl.r = 0.9 * m.noise(5) * (unit(rng) < 0 ? -1.0 : 1.0);
      const guidance::Vec2 sp = control::slot_point(xl, slot);
      const double cl = std::cos(psi_l), sl = std::sin(psi_l);
      vehicle::State xf;
      xf.x = sp.x() + x0(0) * cl - x0(1) * sl;
      xf.y = sp.y() + x0(0) * sl + x0(1) * cl;
      xf.u = xl.u + x0(2);
      xf.r = x0(4);
      xf.v = x0(5);
      xf.psi = psi_l + x0(3) - control::side_slip(xf.u, xf.v);
      Eigen::VectorXd noise = Eigen::VectorXd::Zero(E.cols());  // s1 y1 du psi dr, the leader's two
      vehicle::State xm = xf;
      if (disturbed) {
        for (int j = 0; j < 5; ++j) noise(j) = m.noise(j) * (unit(rng) < 0 ? -1.0 : 1.0);
        xm.x += noise(0) * cl - noise(1) * sl;
        xm.y += noise(0) * sl + noise(1) * cl;
        xm.u += noise(2);
        xm.psi += noise(3);
        xm.r += noise(4);
      }
      control::Gatherer gatherer(nominal, g, slot);
      const guidance::Vec2 leader_at(xl.x, xl.y);
      const control::Command c = gatherer.update(xl, xm, xl.u, &leader_at, 1);
      ASSERT_FALSE(c.saturated);
      vehicle::Input leader_in;
      leader_in.F = vehicle::d_u(nominal, xl.u, xl.v);
      leader_in.G = vehicle::d_r(nominal, xl.u, xl.v, xl.r);
      const double course_l0 = xl.psi + control::side_slip(xl.u, xl.v), r_l0 = xl.r;
      xl = leader_plant.advance(xl, leader_in, h);
      xf = follower_plant.advance(xf, c.input, h);
      const double course_l = xl.psi + control::side_slip(xl.u, xl.v);
      // The leader's course rate over the period, and what the law's
      // reading of it (its yaw rate at the sample) misses.
      noise(5) = control::wrap_angle(course_l - course_l0) / h;
      noise(6) = noise(5) - r_l0;
      ASSERT_LE(std::abs(noise(5)), m.noise(5));
      ASSERT_LE(std::abs(noise(6)), m.noise(6));
      const guidance::Vec2 sp1 = control::slot_point(xl, slot);
      const double c1 = std::cos(course_l), s1 = std::sin(course_l);
      Eigen::VectorXd got(n);
      got << (xf.x - sp1.x()) * c1 + (xf.y - sp1.y()) * s1, -(xf.x - sp1.x()) * s1 + (xf.y - sp1.y()) * c1,
          xf.u - std::hypot(xl.u, xl.v), control::wrap_angle(xf.psi + control::side_slip(xf.u, xf.v) - course_l), xf.r,
          xf.v;
      tally.add(m, x0, got, A * x0 + E * noise, corner == 0 && !disturbed,
                "corner " + std::to_string(corner) + " draw " + std::to_string(draw));
    }
  }
  // Its course errors are larger (tenths of a radian in the approach) and
  // its speed loop slow (speed_gain 0.01 1/s): the along-track offset's
  // second-order geometry, U dpsi^2 / 2, is several per cent of its motion
  // (6.4 % measured).
  tally.expect_linear_part_carries_the_motion("gathering", m.states, 0.1);
}

}  // namespace
}  // namespace shoal::design
