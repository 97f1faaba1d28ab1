#include "design/verify.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <stdexcept>

#include "control/avoidance.h"
#include "control/formation.h"
#include "control/gathering.h"
#include "common/random.h"
#include "control/path_following.h"
#include "control/saturation.h"
#include "guidance/path.h"
#include "vehicle/integrator.h"
#include "vehicle/sampled_hold.h"

// Why these loops and not sim::run_follow / sim::run_formation: both drive the
// controller and the plant with one parameter set (the integrator's), draw
// uniform measurement errors, start the target where the vehicle projects on
// the path, and run_formation switches between gathering and keeping (with
// re-gathering at 4x the handover limits). Verification needs the opposite on
// each point: a nominal controller on a perturbed plant, adversarial errors,
// initial errors in the target's frame, and one law kept all the time. The
// loops below are one controller call and one integrator call per period;
// set-up (path, integrators, controllers) allocates, the stepping does not.

namespace shoal::design {
namespace {

using guidance::Vec2;

constexpr int kMaxVariables = 7;
constexpr double kStartArc = 30;  // m of path before the target's start (clear of the spline's end)

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

// Run i's generator for one purpose (0: the run's draws, 1: the leader's errors).
std::uint64_t run_seed(std::uint64_t seed, int run, int stream) {
  return splitmix64(splitmix64(seed) ^ splitmix64((static_cast<std::uint64_t>(run) << 2) | unsigned(stream)));
}

// mt19937_64 with the explicit bits-to-double mapping of BoundedNoise
// (std::uniform_real_distribution is implementation defined), so a seed
// replays the same verification on every platform.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : g_(seed) {}
  std::uint64_t bits() { return g_(); }
  double unit() { return static_cast<double>(g_() >> 11) * 0x1.0p-53; }  // [0, 1)
  double operator()() { return unit(); }                                  // for UncertaintyBox::sample
  double uniform(double lo, double hi) { return lo + (hi - lo) * unit(); }
  double sign() { return (g_() >> 63) ? 1.0 : -1.0; }

 private:
  std::mt19937_64 g_;
};

enum class Policy { constant, hide, excite };

// Measured channels, for the per-run sign patterns.
enum Channel { kS1, kY1, kPsi, kDu, kDr, kDistance, kBearing, kChannels };

struct RunDraw {
  bool corner = false;
  vehicle::Params plant;
  double speed = 0;      // u_d (the leader's for the formation laws)
  double curvature = 0;  // in [-1, 1]: share of the box's curvature bound
  Policy policy = Policy::constant;
  std::array<double, kChannels> sign{};
  Eigen::VectorXd e0;              // initial error over cert.states (not gathering)
  std::array<double, 2> start{};   // gathering: where on the edge of the initial set
};

// Everything a run draws, in a fixed order, from its own generator. Run i's
// draws do not depend on the number of runs: the first N runs of a longer
// verification are the same N runs. Even runs are corner runs (run 0 all
// coefficients low, run 2 all high, the others a random mask); with j = i / 2,
// corner run j takes curvature +c, -c, 0 for j mod 3 = 0, 1, 2 and the error
// policy (j / 3) mod 3, so nine corner runs in a row meet every pairing; odd
// runs are uniform, with policy j mod 3.
RunDraw draw_run(Law law, const UncertaintyBox& box, const LawCertificate& cert, int i, Rng& rng) {
  RunDraw d;
  d.corner = i % 2 == 0;
  const int j = i / 2;
  const std::uint64_t bits = rng.bits();
  if (d.corner) {
    const std::uint64_t mask = i == 0 ? 0 : i == 2 ? ~std::uint64_t{0} : bits;
    d.plant = box.corner(mask);
  } else {
    d.plant = box.sample(rng);
  }
  const double speed_pick = rng.unit();
  if (d.corner) {
    const bool high = i == 0 ? false : i == 2 ? true : speed_pick >= 0.5;
    d.speed = high ? box.speed.hi : box.speed.lo;
  } else {
    d.speed = box.speed.lo + (box.speed.hi - box.speed.lo) * speed_pick;
  }
  const double curvature_pick = rng.unit();
  static constexpr double kCornerCurvature[3] = {1.0, -1.0, 0.0};
  d.curvature = d.corner ? kCornerCurvature[j % 3] : 2.0 * curvature_pick - 1.0;
  d.policy = static_cast<Policy>(d.corner ? (j / 3) % 3 : j % 3);
  for (double& s : d.sign) s = rng.sign();
  for (double& s : d.start) s = rng.unit();
  if (law != Law::gathering) {
    std::vector<double> angles(cert.blocks.size());
    for (double& a : angles) a = rng.uniform(0.0, 2.0 * M_PI);
    d.e0 = cert.edge_point(angles);
  }
  return d;
}

int index_of(const LawCertificate& cert, const std::string& name) {
  for (std::size_t i = 0; i < cert.states.size(); ++i)
    if (cert.states[i] == name) return static_cast<int>(i);
  return -1;
}

// The initial value of a physical error state; 0 when the certificate has no such state.
double initial(const RunDraw& d, const LawCertificate& cert, const char* name) {
  const int i = index_of(cert, name);
  return i >= 0 && i < d.e0.size() ? d.e0(i) : 0.0;
}

// +-bound with the run's sign policy: `e` is the true error (for hiding it),
// `alternate` the sign of the excitation pattern at this sample.
double adversarial(const RunDraw& d, Channel ch, double bound, double e, double alternate) {
  switch (d.policy) {
    case Policy::constant: return d.sign[ch] * bound;
    case Policy::hide: return e < 0 ? bound : -bound;
    case Policy::excite: return alternate * d.sign[ch] * bound;
  }
  return 0;
}

// The path-following measurement errors of a sample under the run's sign
// policy, against the true errors `e` (for hiding them).
control::PathErrors adversarial_errors(const RunDraw& d, const MeasurementBounds& mb, const control::PathErrors& e,
                                       double alternate) {
  control::PathErrors n;
  n.s1 = adversarial(d, kS1, mb.s1, e.s1, alternate);
  n.y1 = adversarial(d, kY1, mb.y1, e.y1, alternate);
  n.psi = adversarial(d, kPsi, mb.psi, e.psi, alternate);
  n.du = adversarial(d, kDu, mb.du, e.du, alternate);
  n.dr = adversarial(d, kDr, mb.dr, e.dr, alternate);
  return n;
}

// The yaw rate at which the law's dr (r + beta' - c u_d, beta' from the
// controller's model at v = 0) equals `dr`: beta' = -m_ur r / m_v there.
double rate_for(double dr, double curvature, double target_speed, const vehicle::Params& model) {
  return (dr + curvature * target_speed) / (1.0 - model.m_ur() / model.m_v());
}

// An arc of constant curvature c from the origin along +x, `length` long: a
// spline clamped to the arc's end directions through points at most 2 m and
// 5 degrees apart (a line through three points when c = 0). The spline's
// curvature ripples by +-0.13 % between the points (measured at c = 0.12 1/m),
// so the arc is drawn at 0.9985 c: its curvature stays inside [0.997 c, c],
// never beyond the box's bound.
guidance::Path arc(double c, double length, double y_offset = 0) {
  if (std::abs(c) < 1e-12) {
    return guidance::Path::through({Vec2(0, y_offset), Vec2(length / 2, y_offset), Vec2(length, y_offset)});
  }
  c *= 0.9985;
  const double step = std::min(2.0, (5.0 * M_PI / 180.0) / std::abs(c));
  const int n = std::max(2, static_cast<int>(std::ceil(length / step)));
  std::vector<Vec2> pts;
  pts.reserve(n + 1);
  for (int j = 0; j <= n; ++j) {
    const double s = length * j / n, half = 0.5 * c * s;
    pts.emplace_back(std::sin(c * s) / c, y_offset + 2.0 * std::sin(half) * std::sin(half) / c);
  }
  return guidance::Path::through(
      pts, guidance::SplineEnds::clamped(Vec2(1, 0), Vec2(std::cos(c * length), std::sin(c * length))));
}

struct RunResult {
  std::array<double, kMaxVariables> max{};  // largest |e| in steady state, report order
  std::array<double, kMaxVariables> from_start{};  // largest |e| over the whole run (window certificates)
  std::uint64_t periods = 0, saturated = 0;
  // Gathering: the periods after which every sample of the run was inside
  // the admissible set (one past the last sample outside it); -1 when the
  // last sample itself was outside.
  long reach = -1;
  long horizon = 0;   // gathering: the periods it was given
  // A state that is no longer finite: the run diverged, every error is
  // infinite and the run stops there.
  bool blew_up = false;
  bool diverged(const vehicle::State& x) {
    if (std::isfinite(x.x) && std::isfinite(x.y) && std::isfinite(x.psi) && std::isfinite(x.u) &&
        std::isfinite(x.v) && std::isfinite(x.r))
      return false;
    max.fill(HUGE_VAL);
    from_start.fill(HUGE_VAL);
    blew_up = true;
    return true;
  }
  // A non-finite error (a diverged run) is an infinitely large one.
  static void keep(double& m, double e) { m = std::isfinite(e) ? std::max(m, std::abs(e)) : HUGE_VAL; }
  void see(int v, double e) { keep(max[v], e); }
  void see_from_start(int v, double e) { keep(from_start[v], e); }
};

// One period of a leader and a follower under held inputs; false when
// either state diverged (the run stops).
bool advance_pair(RunResult& r, const vehicle::Integrator& plant, const vehicle::Integrator& leader_plant,
                  vehicle::State& xf, vehicle::State& xl, const vehicle::Input& f_in, const vehicle::Input& l_in,
                  double h) {
  vehicle::hold_period(2, h, 1, [&](int i, double dt) {
    if (i == 0) xl = leader_plant.advance(xl, l_in, dt);
    else xf = plant.advance(xf, f_in, dt);
  }, [](int) {});
  return !r.diverged(xf) && !r.diverged(xl);
}

// Path lengths are rounded up to whole kilometres: a path generously long
// for the run, and the same path (the same set-up) for nearby durations,
// which is what lets a test show that the stepping loops do not allocate.
double path_length(double needed) { return 1000.0 * std::ceil(needed / 1000.0); }

std::uint64_t period_count(double duration, double h) {
  return static_cast<std::uint64_t>(std::floor(duration / h + 1e-9));
}

// A vehicle on its path at arc length s, at speed u, with no path error.
vehicle::State on_path(const guidance::Path& path, double s, double u, const vehicle::Params& model) {
  vehicle::State x;
  const Vec2 p = path.position(s);
  x.x = p.x();
  x.y = p.y();
  x.psi = path.heading(s);
  x.u = u;
  x.r = rate_for(0.0, path.curvature(s), u, model);
  return x;
}

control::PathErrors leader_errors(BoundedNoise& noise, const MeasurementBounds& b) {
  return control::draw_path_errors(noise, b);  // the leader's own errors
}

// --- Path following: s1, du, y1, psi, dr --------------------------------------

RunResult run_path_following(const control::Gains& g, const UncertaintyBox& box, const LawCertificate& cert,
                             const RunDraw& d, const VerifyOptions& o) {
  const vehicle::Params& model = box.nominal;
  const MeasurementBounds& mb = box.measurement;
  const double h = g.h;
  const guidance::Path path = arc(d.curvature * box.curvature, path_length(kStartArc + d.speed * o.duration + 100));
  control::PathFollower law(model, g, &path, kStartArc);
  law.set_nominal_speed(d.speed);
  const vehicle::Integrator plant(d.plant);

  // Initial condition in the certificate's coordinates (path_following_model),
  // which are taken from the arc's steady turn: its sway v_eq = -(m_ur /
  // -Y_uv) c u_d (the plant's coefficients) and heading psi_F - atan(v_eq /
  // u_d). The target at kStartArc; s1, y1 place the vehicle in its frame; v
  // is the sway less v_eq; psi (= heading error + v / V, V the box's center
  // speed) turns the heading; du sets u; dr (= (1 - q_r) (r - c u_d) - q_v v,
  // the model's q) sets r; beta_step (the law's linearized beta' less the one
  // it kept) sets the kept beta', with the force it held then the
  // feedforward of the start (u' = 0).
  const double q_r = model.m_ur() / model.m_v(), q_v = -model.Y_uv / model.m_v();
  const double c0 = path.curvature(kStartArc);
  const double v_eq = -d.plant.m_ur() / -d.plant.Y_uv * c0 * d.speed;
  vehicle::State x;
  double kept_beta_rate = 0;
  {
    const Vec2 P = path.position(kStartArc), T = path.tangent(kStartArc), N(-T.y(), T.x());
    const Vec2 p = P + initial(d, cert, "s1") * T + initial(d, cert, "y1") * N;
    const double dv = initial(d, cert, "v");
    const double rt = (initial(d, cert, "dr") + q_v * dv) / (1 - q_r);
    x.x = p.x();
    x.y = p.y();
    x.v = v_eq + dv;
    x.psi = path.heading(kStartArc) + initial(d, cert, "psi") - dv / box.speed.mid() - std::atan(v_eq / d.speed);
    x.u = d.speed + initial(d, cert, "du");
    x.r = rt + c0 * d.speed;
    kept_beta_rate = -q_r * x.r - q_v * x.v - initial(d, cert, "beta_step");
  }
  law.resume(vehicle::d_u(model, x.u, x.v), kept_beta_rate);

  RunResult r;
  double last_force = vehicle::d_u(model, x.u, x.v);  // the law's own record of the held force (for beta')
  const std::uint64_t periods = period_count(o.duration, h);
  for (std::uint64_t k = 0; k < periods; ++k) {
    const double t = double(k) * h;
    const bool at_end = law.target_at_end();
    // The true errors the law is about to measure.
    const control::PathErrors e = control::path_errors(model, path, x, law.target_s(), at_end ? 0.0 : d.speed, last_force);
    const double alt = (k & 1) ? -1.0 : 1.0;
    const control::PathErrors n = adversarial_errors(d, mb, e, alt);
    const control::Command c = law.update(x, n);
    last_force = c.input.F;
    if (!at_end) {
      const control::PathErrors& te = law.errors();  // true errors at t_k
      const double seen[6] = {te.s1, te.du, te.y1, te.psi, te.dr, x.v - v_eq};
      for (int i = 0; i < 6; ++i) {
        r.see_from_start(i, seen[i]);
        if (t >= o.settle) r.see(i, seen[i]);
      }
    }
    ++r.periods;
    r.saturated += c.saturated;
    vehicle::hold_period(h, [&](double dt) { x = plant.advance(x, c.input, dt); });
    if (r.diverged(x)) break;
  }
  return r;
}

// --- Formation keeping: ds, dV, dtheta, dpsi, r, v (model states these, F, G, z_s, z_theta) ---

RunResult run_formation(const control::Gains& g, const UncertaintyBox& box, const LawCertificate& cert,
                        const RunDraw& d, const VerifyOptions& o, std::uint64_t noise_seed) {
  const vehicle::Params& model = box.nominal;
  const MeasurementBounds& mb = box.measurement;
  const control::Slot slot = control::Slot::left();
  const double h = g.h;
  const int mu = g.formation.mu;
  const guidance::Path path =
      arc(d.curvature * box.leader_curvature, path_length(kStartArc + d.speed * o.duration + 100));
  control::PathFollower leader_law(model, g, &path, kStartArc);
  leader_law.set_nominal_speed(d.speed);
  const vehicle::Integrator leader_plant(model);  // the leader: the nominal vehicle, its own errors
  control::FormationKeeper keeper(model, g, slot);
  const vehicle::Integrator plant(d.plant);
  BoundedNoise leader_noise(noise_seed);

  // Initial condition: the leader on its path at u_d; the follower at
  // s = s* + ds, theta = theta* + dtheta, course the leader's + dpsi (its
  // heading less the side-slip of its sway v), speed the leader's + dV, yaw
  // rate r. F, G (the
  // held feedback) and the observers z_s, z_theta are controller internals:
  // they start at their natural zero (a fresh keeper: its first period holds
  // the feedforward only, the observers are 0).
  vehicle::State xl = on_path(path, kStartArc, d.speed, model), xf;
  {
    const double course_l = xl.psi;  // v = 0
    const double course_f = course_l + initial(d, cert, "dpsi");
    const double s = slot.distance + initial(d, cert, "ds");
    const double theta = slot.bearing + initial(d, cert, "dtheta");
    xf.x = xl.x - s * std::cos(theta + course_f);
    xf.y = xl.y - s * std::sin(theta + course_f);
    xf.u = xl.u + initial(d, cert, "dV");
    xf.v = initial(d, cert, "v");
    xf.psi = course_f - control::side_slip(xf.u, xf.v);
    xf.r = initial(d, cert, "r");
  }

  RunResult r;
  const std::uint64_t periods = period_count(o.duration, h);
  const std::vector<double>& a_s = g.formation.a_s;
  const std::vector<double>& a_theta = g.formation.a_theta;
  for (std::uint64_t k = 0; k < periods; ++k) {
    const double t = double(k) * h;
    {
      const control::RelativePose rp = control::relative_pose(xl, xf);
      // The follower's speed and course against the nominal motion along the lane.
      const double course = xf.psi + control::side_slip(xf.u, xf.v);
      const double seen[6] = {rp.s - slot.distance,
                              xf.u - d.speed,
                              control::modulo_pi(rp.theta - slot.bearing),
                              control::wrap_angle(course - path.heading(leader_law.target_s())),
                              xf.r,
                              xf.v};
      for (int i = 0; i < 6; ++i) {
        r.see_from_start(i, seen[i]);
        if (t >= o.settle) r.see(i, seen[i]);
      }
    }
    const control::Command lc = leader_law.update(xl, leader_errors(leader_noise, mb));
    const control::Command fc = keeper.update(xf);
    ++r.periods;
    r.saturated += fc.saturated;
    const auto advance = [&](int i, double step) {
      if (i == 0) xl = leader_plant.advance(xl, lc.input, step);
      else xf = plant.advance(xf, fc.input, step);
    };
    vehicle::hold_period(2, h, mu, advance, [&](int nu) {
      const control::RelativePose rp = control::relative_pose(xl, xf);
      const double es = rp.s - slot.distance, et = control::modulo_pi(rp.theta - slot.bearing);
      // The excitation pattern: the sign of the rate observer's weight of this sample.
      const double alt_s = a_s[nu] < 0 ? -1.0 : 1.0, alt_t = a_theta[nu] < 0 ? -1.0 : 1.0;
      const double ns = adversarial(d, kDistance, mb.distance, es, alt_s);
      const double nt = adversarial(d, kBearing, mb.bearing, et, alt_t);
      keeper.observe(rp.s + ns, rp.theta + nt);
    });
    if (r.diverged(xf) || r.diverged(xl)) break;
  }
  return r;
}

// Lateral offset of a slot from its leader's track (left of the course > 0)
// and its distance behind the leader.
double slot_lateral(const control::Slot& s) { return -s.distance * std::sin(s.bearing); }
double slot_behind(const control::Slot& s) { return s.distance * std::cos(s.bearing); }

// --- Avoidance in formation: s1, du, ds, y1, psi, dr -----------------------------

RunResult run_avoidance(const control::Gains& g, const UncertaintyBox& box, const LawCertificate& cert,
                        const RunDraw& d, const VerifyOptions& o, std::uint64_t noise_seed) {
  const vehicle::Params& model = box.nominal;
  const MeasurementBounds& mb = box.measurement;
  const control::Slot slot = control::Slot::left();
  const double h = g.h;
  const double lateral = slot_lateral(slot);
  const double leader_s0 = 100;  // room behind the leader for the follower's target
  const double length = path_length(leader_s0 + (d.speed + g.gathering.max_extra_speed + 0.5) * o.duration + 100);
  const guidance::Path lane = arc(0, length);
  const guidance::Path detour = arc(0, length, lateral);  // the follower's parallel path
  control::PathFollower leader_law(model, g, &lane, leader_s0);
  leader_law.set_nominal_speed(d.speed);
  const vehicle::Integrator leader_plant(model);
  const vehicle::Integrator plant(d.plant);
  BoundedNoise leader_noise(noise_seed);

  // Initial condition in the certificate's coordinates (avoidance_model:
  // path following's on a straight detour, plus ds): the leader on its lane
  // at u_d. The follower at lateral + y1 from the lane, as far behind the
  // leader as makes its distance s* + ds (abeam if that is shorter than the
  // lateral offset), its target s1 behind it on the detour; sway v, heading
  // psi - v / V, surge u_d + du (du is u - u_d here: the law's own du is
  // against its target's speed u_l + gamma ds), yaw rate from dr and v,
  // the kept beta' from beta_step, as in path following.
  const double q_r = model.m_ur() / model.m_v(), q_v = -model.Y_uv / model.m_v();
  vehicle::State xl = on_path(lane, leader_s0, d.speed, model), xf;
  double target_s0 = 0;
  {
    const double y = lateral + initial(d, cert, "y1");
    const double dist = slot.distance + initial(d, cert, "ds");
    const double behind = std::sqrt(std::max(0.0, dist * dist - y * y));
    xf.x = xl.x - behind;
    xf.y = y;
    target_s0 = xf.x - initial(d, cert, "s1");  // the detour starts at x = 0
    xf.v = initial(d, cert, "v");
    xf.psi = initial(d, cert, "psi") - xf.v / box.speed.mid();
    xf.u = d.speed + initial(d, cert, "du");
    xf.r = (initial(d, cert, "dr") + q_v * xf.v) / (1 - q_r);
  }
  control::FormationAvoider avoider(model, g, &detour, target_s0, slot.distance);
  avoider.resume(vehicle::d_u(model, xf.u, xf.v), -q_r * xf.r - q_v * xf.v - initial(d, cert, "beta_step"));

  // The measurement errors: the path-following errors of the follower's law
  // (as in path following), and a distance error (the leader's measured
  // position moved along the line of sight so that the measured distance is
  // off by exactly +-bound).
  control::PathErrors last{initial(d, cert, "s1"), initial(d, cert, "y1"), initial(d, cert, "psi"),
                           initial(d, cert, "du"), initial(d, cert, "dr")};
  double last_ds = initial(d, cert, "ds");
  double last_force = vehicle::d_u(model, xf.u, xf.v);
  RunResult r;
  const std::uint64_t periods = period_count(o.duration, h);
  for (std::uint64_t k = 0; k < periods; ++k) {
    const double t = double(k) * h;
    const control::Command lc = leader_law.update(xl, leader_errors(leader_noise, mb));
    // Hiding uses the true errors of the last sample (the avoider computes
    // the target speed of this one inside).
    const double alt = (k & 1) ? -1.0 : 1.0;
    const control::PathErrors n = adversarial_errors(d, mb, last, alt);
    const double s_true = std::hypot(xl.x - xf.x, xl.y - xf.y);
    const double nd = adversarial(d, kDistance, mb.distance, last_ds, alt);
    vehicle::State lm = xl;
    {
      const double dx = xl.x - xf.x, dy = xl.y - xf.y, dm = std::hypot(dx, dy);
      if (dm > 1e-9) {
        lm.x = xf.x + (s_true + nd) * dx / dm;
        lm.y = xf.y + (s_true + nd) * dy / dm;
      }
    }
    const bool at_end = avoider.done();
    const double target_s = avoider.law().target_s();
    const double leader_speed = std::hypot(xl.u, xl.v);
    const control::Command c = avoider.update(lm, xf, leader_speed, n);
    const double target_speed = at_end ? 0.0 : avoider.law().nominal_speed();
    last = control::path_errors(model, detour, xf, target_s, target_speed, last_force);
    last_ds = s_true - slot.distance;
    last_force = c.input.F;
    if (!at_end) {
      const double seen[7] = {last.s1, xf.u - d.speed, last_ds, last.y1, last.psi, last.dr, xf.v};
      for (int i = 0; i < 7; ++i) {
        r.see_from_start(i, seen[i]);
        if (t >= o.settle) r.see(i, seen[i]);
      }
    }
    ++r.periods;
    r.saturated += c.saturated;
    if (!advance_pair(r, plant, leader_plant, xf, xl, c.input, lc.input, h)) break;
  }
  return r;
}

// --- Gathering: periods to the keeping law's admissible set -------------------------

// Gatherer::ready()'s test on true states.
bool admissible(const vehicle::State& l, const vehicle::State& f, const control::Slot& slot,
                const control::GatheringParams& gp) {
  return control::ready_for_handover(l, f, slot, gp);
}

// A point on the edge of |along| <= A, |across| <= C (from the slot point,
// along / across the leader's course) on the slot's side of the leader's
// track (at least 1 m off it): at corner runs one of the rectangle's corners
// on that side, else uniform along the part of the edge on that side.
Vec2 gathering_start(const RunDraw& d, double A, double C, double lateral) {
  const double side = lateral < 0 ? -1.0 : 1.0;
  const double amin = 1.0 - std::abs(lateral);  // across, counted towards the slot's side, must exceed this
  const bool bottom = -C > amin;
  if (d.corner) {
    const int n = bottom ? 4 : 2;
    const int pick = std::min(n - 1, static_cast<int>(d.start[0] * n));
    const double along = (pick & 1) ? A : -A, across = pick < 2 ? C : -C;
    return {along, side * across};
  }
  const double low = std::max(-C, amin);
  const double top_len = 2 * A, side_len = std::max(0.0, C - low), bottom_len = bottom ? 2 * A : 0.0;
  const double total = top_len + 2 * side_len + bottom_len;
  double t = d.start[0] * total;
  if (total <= 0) return {0, 0};
  if (t < top_len) return {-A + t, side * C};
  t -= top_len;
  if (t < side_len) return {-A, side * (C - t)};
  t -= side_len;
  if (t < side_len) return {A, side * (C - t)};
  t -= side_len;
  return {-A + t, -side * C};
}

RunResult run_gathering(const control::Gains& g, const UncertaintyBox& box, const LawCertificate& cert,
                        const RunDraw& d, const VerifyOptions& o, std::uint64_t noise_seed) {
  const vehicle::Params& model = box.nominal;
  const MeasurementBounds& mb = box.measurement;
  const control::Slot slot = control::Slot::left();
  const double h = g.h;
  // At least the certified number of periods, so that not arriving is an exceedance.
  const std::uint64_t periods = std::max<std::uint64_t>(period_count(o.duration, h),
                                                        static_cast<std::uint64_t>(std::max(0, cert.admissible_periods)) + 1);
  const double leader_s0 = box.gathering_along + slot_behind(slot) + 100;
  const guidance::Path lane = arc(0, path_length(leader_s0 + d.speed * double(periods) * h + 100));
  control::PathFollower leader_law(model, g, &lane, leader_s0);
  leader_law.set_nominal_speed(d.speed);
  const vehicle::Integrator leader_plant(model);
  control::Gatherer gatherer(model, g, slot);
  const vehicle::Integrator plant(d.plant);
  BoundedNoise leader_noise(noise_seed);

  // Initial condition: the leader on its lane at u_d; the follower at
  // (along, across) from the slot point, on the edge of the initial set,
  // heading along the leader's course at the leader's speed.
  vehicle::State xl = on_path(lane, leader_s0, d.speed, model), xf;
  {
    const Vec2 off = gathering_start(d, box.gathering_along, box.gathering_across, slot_lateral(slot));
    const Vec2 p = control::slot_point(xl, slot) + off;  // the lane runs along +x
    xf.x = p.x();
    xf.y = p.y();
    xf.u = d.speed;
  }

  // Gatherer reads true states: the errors enter as a navigation error of
  // the follower (position along / across the leader's course by s1 / y1,
  // course psi, surge du, yaw rate dr). Hiding uses the true offsets from
  // the slot, the course error, the speed difference and the yaw rate.
  // Every sample's true state is tested with ready()'s test: the run's
  // count is the periods after which all its samples passed it (what the
  // certificate's admissible_periods claims); the certificate's states (a,
  // c, dV, dpsi, r, v of gathering_model) are recorded at every sample.
  RunResult r;
  r.horizon = static_cast<long>(periods);
  long last_outside = -1;
  for (std::uint64_t k = 0; k < periods; ++k) {
    if (!admissible(xl, xf, slot, g.gathering)) last_outside = static_cast<long>(k);
    const control::Command lc = leader_law.update(xl, leader_errors(leader_noise, mb));
    const double course_l = xl.psi + std::atan2(xl.v, xl.u);
    const double cl = std::cos(course_l), sl = std::sin(course_l);
    const Vec2 sp = control::slot_point(xl, slot);
    const double along = (xf.x - sp.x()) * cl + (xf.y - sp.y()) * sl;
    const double across = -(xf.x - sp.x()) * sl + (xf.y - sp.y()) * cl;
    const double course_f = xf.psi + std::atan2(xf.v, xf.u);
    const double seen[6] = {along, across, xf.u - std::hypot(xl.u, xl.v), control::wrap_angle(course_f - course_l),
                            xf.r, xf.v};
    for (int i = 0; i < 6; ++i) {
      r.see_from_start(i, seen[i]);
      if (double(k) * h >= o.settle) r.see(i, seen[i]);
    }
    const double alt = (k & 1) ? -1.0 : 1.0;
    const double na = adversarial(d, kS1, mb.s1, along, alt), nc = adversarial(d, kY1, mb.y1, across, alt);
    vehicle::State xm = xf;
    xm.x += na * cl - nc * sl;
    xm.y += na * sl + nc * cl;
    xm.psi += adversarial(d, kPsi, mb.psi, control::wrap_angle(xf.psi + std::atan2(xf.v, xf.u) - course_l), alt);
    xm.u += adversarial(d, kDu, mb.du, std::hypot(xf.u, xf.v) - std::hypot(xl.u, xl.v), alt);
    xm.r += adversarial(d, kDr, mb.dr, xf.r, alt);
    // The leader among the vehicles it keeps clear of, as in a mission.
    const Vec2 leader_at(xl.x, xl.y);
    const control::Command c = gatherer.update(xl, xm, std::hypot(xl.u, xl.v), &leader_at, 1);
    ++r.periods;
    r.saturated += c.saturated;
    if (!advance_pair(r, plant, leader_plant, xf, xl, c.input, lc.input, h)) break;
  }
  const bool ends_inside = !r.blew_up && r.periods == periods && last_outside < static_cast<long>(periods) - 1;
  r.reach = ends_inside ? last_outside + 1 : -1;
  return r;
}

std::vector<std::string> reported_states(Law law) {
  switch (law) {
    case Law::path_following: return {"s1", "du", "y1", "psi", "dr", "v"};
    case Law::formation: return {"ds", "dV", "dtheta", "dpsi", "r", "v"};
    case Law::avoidance: return {"s1", "du", "ds", "y1", "psi", "dr", "v"};
    case Law::gathering: return {"a", "c", "dV", "dpsi", "r", "v"};
  }
  return {};
}

}  // namespace

VerifyReport verify(Law law, const control::Gains& gains, const UncertaintyBox& box, const LawCertificate& cert,
                    const VerifyOptions& opt) {
  if (cert.law != law)
    throw std::invalid_argument(std::string("verify: the certificate is for ") + law_name(cert.law) + ", not " +
                                law_name(law));
  if (opt.runs < 0) throw std::invalid_argument("verify: runs must be >= 0");
  if (!(opt.duration > 0) || !(gains.h > 0)) throw std::invalid_argument("verify: duration and h must be > 0");
  if (!(opt.settle < opt.duration))
    throw std::invalid_argument("verify: settle must be shorter than the duration (no steady state)");
  if (law == Law::formation) {
    const auto& f = gains.formation;
    if (f.mu < 1 || f.mu > control::FormationKeeper::kMaxMemory || int(f.a_s.size()) < f.mu ||
        int(f.a_theta.size()) < f.mu)
      throw std::invalid_argument("verify: the formation gains need mu in [1, 16] and mu observer weights");
  }

  VerifyReport rep;
  rep.law = law;
  rep.runs = opt.runs;
  VerifyOptions o = opt;
  if (cert.window) {
    // Steady state from the certificate's entry time on, for as long a
    // window as asked.
    o.settle = std::max(opt.settle, cert.periods * gains.h);
    o.duration = o.settle + (opt.duration - opt.settle);
  }
  rep.duration = o.duration;
  rep.settle = o.settle;
  const std::vector<std::string> names = reported_states(law);
  for (const std::string& n : names) {
    if (index_of(cert, n) < 0)
      throw std::invalid_argument("verify: the " + std::string(law_name(law)) + " certificate has no state '" + n +
                                  "'");
    rep.variables.push_back({n, 0.0, cert.bound(n)});
  }
  // A window certificate also bounds every sample from the start (its transient).
  const std::size_t steady_count = rep.variables.size();
  if (cert.window)
    for (const std::string& n : names)
      rep.variables.push_back({n + " (from t=0)", 0.0, cert.transient(index_of(cert, n))});
  if (law == Law::gathering) rep.variables.push_back({"periods", 0.0, double(cert.admissible_periods)});
  // The largest value over the runs, the run it came from, the runs above the bound.
  auto gather = [](VariableReport& v, double value, int run) {
    if (v.worst_run < 0 || value > v.observed) {
      v.observed = value;
      v.worst_run = run;
    }
    if (value > v.certified) ++v.runs_exceeding;
    return value > v.certified;
  };

  std::uint64_t periods = 0, saturated = 0;
  for (int i = 0; i < opt.runs; ++i) {
    Rng rng(run_seed(opt.seed, i, 0));
    const RunDraw d = draw_run(law, box, cert, i, rng);
    const std::uint64_t noise_seed = run_seed(opt.seed, i, 1);
    RunResult r;
    switch (law) {
      case Law::path_following: r = run_path_following(gains, box, cert, d, o); break;
      case Law::formation: r = run_formation(gains, box, cert, d, o, noise_seed); break;
      case Law::avoidance: r = run_avoidance(gains, box, cert, d, o, noise_seed); break;
      case Law::gathering: r = run_gathering(gains, box, cert, d, o, noise_seed); break;
    }
    periods += r.periods;
    saturated += r.saturated;
    rep.diverged += r.blew_up;
    if (law == Law::gathering) {
      // Not staying inside by the end of the horizon (at least
      // admissible_periods + 1), or diverging, counts as needing one period
      // more than the horizon: above the certificate.
      const long needed = r.reach >= 0 ? r.reach : r.horizon + 1;
      rep.unreached += r.reach < 0;
      rep.max_periods = std::max(rep.max_periods, static_cast<int>(needed));
      rep.exceedances += gather(rep.variables.back(), double(needed), i);
    }
    for (std::size_t j = 0; j < (cert.window ? 2 : 1) * steady_count; ++j) {
      const double value = j < steady_count ? r.max[j] : r.from_start[j - steady_count];
      rep.exceedances += gather(rep.variables[j], value, i);
    }
  }
  rep.saturated_share = periods ? double(saturated) / double(periods) : 0.0;
  return rep;
}

}  // namespace shoal::design
