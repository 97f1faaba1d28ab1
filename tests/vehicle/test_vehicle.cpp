// The vehicle model: eqs. (1)-(2) against an independent integration, the
// physical checks the reference asks of any coefficient set, the current
// convention, and the vehicle file's refusals.
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "common/input_error.h"
#include "vehicle/current.h"
#include "vehicle/integrator.h"
#include "vehicle/params_io.h"
#include "vehicle/vehicle.h"

namespace {

namespace vh = shoal::vehicle;
namespace fs = std::filesystem;

constexpr double kPi = 3.14159265358979323846;
constexpr double kH = 0.2;  // the paper's control period

const vh::Params& paper() {
  static const vh::Params p = vh::load_params(std::string(SHOAL_SOURCE_DIR) + "/models/vehicles/paper_auv.yaml");
  return p;
}

double max_diff(const vh::State& a, const vh::State& b) {
  return std::max({std::abs(a.x - b.x), std::abs(a.y - b.y), std::abs(a.psi - b.psi), std::abs(a.u - b.u),
                   std::abs(a.v - b.v), std::abs(a.r - b.r)});
}

// ---------------------------------------------------------------------------
// An independent integration: the paper's eqs. (1)-(2) typed out again as
// printed (u^2, not u|u|: the runs below keep u > 0), on a plain array, with
// its own classical RK4 at a step 20 times finer than the library's.
using Y = std::array<double, 6>;  // x, y, psi, u, v, r

Y paper_rhs(const Y& s, double F, double G) {
  const double m = 2200, Iz = 2000;
  const double X_udot = -234, Y_vdot = -1696, N_rdot = -1610, X_uu = -30.3, X_vv = 417, Y_uv = -787, Y_r = 925,
               Y_vabsv = -394, N_uv = -228, N_vabsv = 0, N_ur = -1934;
  const double psi = s[2], u = s[3], v = s[4], r = s[5];
  const double m_u = m - X_udot, m_v = m - Y_vdot, m_r = Iz - N_rdot, m_ur = m - Y_r;
  const double d_u = -X_uu * u * u - X_vv * v * v;
  const double d_v = -Y_uv * u * v - Y_vabsv * v * std::abs(v);
  const double d_r = -N_uv * u * v - N_vabsv * v * std::abs(v) - N_ur * u * r;
  return {u * std::cos(psi) - v * std::sin(psi), u * std::sin(psi) + v * std::cos(psi), r, (F - d_u) / m_u,
          (-m_ur * u * r - d_v) / m_v, (G - d_r) / m_r};
}

Y reference_integration(Y s, double F, double G, double T, int steps) {
  const double dt = T / steps;
  auto add = [](const Y& a, double k, const Y& b) {
    Y c;
    for (int i = 0; i < 6; ++i) c[i] = a[i] + k * b[i];
    return c;
  };
  for (int n = 0; n < steps; ++n) {
    const Y k1 = paper_rhs(s, F, G), k2 = paper_rhs(add(s, dt / 2, k1), F, G);
    const Y k3 = paper_rhs(add(s, dt / 2, k2), F, G), k4 = paper_rhs(add(s, dt, k3), F, G);
    for (int i = 0; i < 6; ++i) s[i] += dt / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
  }
  return s;
}

TEST(VehicleFile, PaperVehicleIsTheReferenceStandIn) {
  const vh::Params& p = paper();
  EXPECT_TRUE(p.stand_in);
  EXPECT_EQ(p.name, "paper_auv");
  EXPECT_EQ(p.m, 2200);
  EXPECT_EQ(p.Iz, 2000);
  EXPECT_DOUBLE_EQ(p.m_u(), 2434);
  EXPECT_DOUBLE_EQ(p.m_v(), 3896);
  EXPECT_DOUBLE_EQ(p.m_r(), 3610);
  EXPECT_DOUBLE_EQ(p.m_ur(), 1275);
}

TEST(Dynamics, RatesAreThePapersEquations) {
  // Random states with u > 0, where the paper's u^2 and our u|u| agree.
  std::uint64_t seed = 12345;
  auto uniform = [&seed](double lo, double hi) {
    seed = seed * 6364136223846793005ULL + 1442695040888963407ULL;
    return lo + (hi - lo) * static_cast<double>(seed >> 11) / 9007199254740992.0;
  };
  for (int i = 0; i < 1000; ++i) {
    const vh::State s{uniform(-50, 50), uniform(-50, 50), uniform(-7, 7), uniform(0, 3), uniform(-1, 1),
                      uniform(-0.5, 0.5)};
    const double F = uniform(-400, 400), G = uniform(-300, 300);
    const vh::State d = vh::rates(paper(), s, {F, G});
    const Y e = paper_rhs({s.x, s.y, s.psi, s.u, s.v, s.r}, F, G);
    const std::array<double, 6> got{d.x, d.y, d.psi, d.u, d.v, d.r};
    for (int k = 0; k < 6; ++k) ASSERT_NEAR(got[k], e[k], 1e-12 * (1 + std::abs(e[k]))) << "component " << k;
  }
}

TEST(Dynamics, AgreesWithAnIndependentIntegration) {
  struct Case {
    double F, G;
    Y s0;
  } cases[] = {
      {150, 40, {0, 0, 0, 1.5, 0, 0}},         // accelerating into a left turn
      {320, -160, {10, -5, 1.0, 1.0, 0.2, 0.1}},  // the paper's feedback budget, turning right
      {68.175, 0, {0, 0, 0, 1.5, 0, 0}},       // steady straight run
  };
  const vh::Integrator integ(paper());
  for (const auto& c : cases) {
    vh::State s{c.s0[0], c.s0[1], c.s0[2], c.s0[3], c.s0[4], c.s0[5]};
    for (int k = 0; k < 50; ++k) s = integ.advance(s, {c.F, c.G}, kH);  // 10 s in control periods
    const Y ref = reference_integration(c.s0, c.F, c.G, 10.0, 10000);
    const vh::State e{ref[0], ref[1], ref[2], ref[3], ref[4], ref[5]};
    const double err = max_diff(s, e);
    std::printf("  F=%g G=%g: final x=%.6f y=%.6f psi=%.6f u=%.6f, max |library - reference| = %.2e\n", c.F, c.G,
                s.x, s.y, s.psi, s.u, err);
    EXPECT_LT(err, 1e-6);
    EXPECT_GT(s.u, 0);  // the comparison is only meaningful where u^2 = u|u|
  }
}

TEST(Integrator, HalvingTheSubstepChangesLittle) {
  const vh::Integrator coarse(paper()), fine(paper(), {}, vh::Integrator::kDefaultMaxSubstep / 2);
  EXPECT_EQ(coarse.substeps(kH), 10);
  EXPECT_EQ(fine.substeps(kH), 20);
  // A demanding state: fast, side-slipping, yawing, full feedback budget.
  const vh::State s0{0, 0, 0.3, 3.0, -0.4, 0.3};
  const vh::Input in{320, -160};
  const double d02 = max_diff(coarse.advance(s0, in, kH), fine.advance(s0, in, kH));
  vh::State a = s0, b = s0;
  for (int k = 0; k < 50; ++k) a = coarse.advance(a, in, kH), b = fine.advance(b, in, kH);
  const double d10 = max_diff(a, b);
  std::printf("  halving the 0.02 s sub-step: change %.2e over 0.2 s, %.2e over 10 s\n", d02, d10);
  EXPECT_LT(d02, 1e-6);
  EXPECT_LT(d10, 1e-6);
  std::printf("  fastest linear rate of the stand-in: %.4f 1/s at 1.5 m/s, %.4f 1/s at 3 m/s\n",
              vh::fastest_rate(paper(), 1.5), vh::fastest_rate(paper(), 3.0));
  EXPECT_NEAR(vh::fastest_rate(paper(), 1.0), 0.589, 1e-3);  // the number the header's justification uses
}

TEST(Integrator, ZeroDurationIsIdentityAndPeriodsCompose) {
  const vh::Integrator integ(paper());
  const vh::State s0{1, 2, 0.5, 1.2, 0.1, -0.05};
  EXPECT_EQ(max_diff(integ.advance(s0, {100, 20}, 0), s0), 0);
  EXPECT_EQ(integ.substeps(1.0), 50);
  EXPECT_EQ(integ.substeps(0.01), 1);
  EXPECT_EQ(integ.substeps(0.021), 2);
  // One 0.4 s call = two 0.2 s calls (same 0.02 s sub-steps).
  const vh::State once = integ.advance(s0, {100, 20}, 0.4);
  const vh::State twice = integ.advance(integ.advance(s0, {100, 20}, 0.2), {100, 20}, 0.2);
  EXPECT_LT(max_diff(once, twice), 1e-13);
}

TEST(Dynamics, ZeroInputSurgeDecaysMonotonically) {
  // With v = r = 0 and no input, eq. (2) is m_u u' = X_uu u^2, whose solution
  // is u(t) = u0 / (1 + k u0 t), k = -X_uu / m_u.
  const vh::Integrator integ(paper());
  const double u0 = 1.5, k = -paper().X_uu / paper().m_u();
  vh::State s{0, 0, 0, u0, 0, 0};
  double prev = s.u, worst = 0;
  double t = 0;
  double t_half = -1;
  for (int n = 1; n <= 3000; ++n) {  // 600 s
    s = integ.advance(s, {}, kH);
    t = n * kH;
    ASSERT_LT(s.u, prev) << "at t = " << t;
    ASSERT_GT(s.u, 0);
    ASSERT_EQ(s.v, 0);
    ASSERT_EQ(s.r, 0);
    ASSERT_EQ(s.psi, 0);
    worst = std::max(worst, std::abs(s.u - u0 / (1 + k * u0 * t)));
    if (t_half < 0 && s.u <= u0 / 2) t_half = t;
    prev = s.u;
  }
  std::printf("  zero input from u = 1.5 m/s: u(10 s) = %.6f, u(60 s) = %.6f, u(600 s) = %.6f m/s;"
              " half speed at t = %.1f s (analytic %.1f s); max |u - analytic| = %.2e\n",
              u0 / (1 + k * u0 * 10), u0 / (1 + k * u0 * 60), s.u, t_half, 1 / (k * u0), worst);
  EXPECT_LT(worst, 1e-9);
  EXPECT_NEAR(s.x, std::log(1 + k * u0 * t) / k, 1e-6);  // x = integral of u
}

TEST(Dynamics, StraightLineIsStableInSwayAndYaw) {
  const vh::Params& p = paper();
  EXPECT_LT(p.Y_uv, 0);
  EXPECT_LT(p.N_ur, 0);
  const vh::Integrator integ(p);
  const double u0 = 1.5, F = -p.X_uu * u0 * u0;  // thrust holding u0 on a straight line
  vh::State s{0, 0, 0, u0, 0.05, 0.02};
  const double e0 = std::hypot(s.v, s.r);
  double e = e0;
  for (int n = 1; n <= 300; ++n) {  // 60 s
    s = integ.advance(s, {F, 0}, kH);
    e = std::hypot(s.v, s.r);
  }
  std::printf("  perturbation v = 0.05 m/s, r = 0.02 rad/s at u = 1.5 m/s: |(v, r)| %.3e -> %.3e after 60 s\n", e0, e);
  EXPECT_LT(e, 1e-4 * e0);
  EXPECT_NEAR(s.u, u0, 1e-3);
}

// ---------------------------------------------------------------------------
// Steady turn at the paper's curvature bound.
struct Turn {
  vh::State s;
  double curvature, beta, drift;
};

Turn steady_turn(const vh::Integrator& integ, double F, double G) {
  vh::State s{0, 0, 0, 1.5, 0, 0};
  vh::State before;
  for (int n = 1; n <= 5000; ++n) {  // 1000 s: the slow surge mode settles to ~1e-11
    if (n == 4950) before = s;
    s = integ.advance(s, {F, G}, kH);
  }
  const double vt = std::hypot(s.u, s.v);
  return {s, s.r / vt, std::atan2(s.v, s.u),
          std::max({std::abs(s.u - before.u), std::abs(s.v - before.v), std::abs(s.r - before.r)})};
}

TEST(Dynamics, SteadyTurnAtTheCurvatureLimitSideSlipsAboutTenDegrees) {
  const vh::Integrator integ(paper());
  const double F = -paper().X_uu * 1.5 * 1.5;  // 68.2 N: 1.5 m/s on a straight line
  const double target = 0.12;                  // c_c, 1/m
  double lo = 0, hi = 2000;
  ASSERT_LT(steady_turn(integ, F, lo).curvature, target);
  ASSERT_GT(steady_turn(integ, F, hi).curvature, target);
  for (int i = 0; i < 40; ++i) {
    const double mid = (lo + hi) / 2;
    (steady_turn(integ, F, mid).curvature < target ? lo : hi) = mid;
  }
  const double G = (lo + hi) / 2;
  const Turn t = steady_turn(integ, F, G);
  const double beta_deg = t.beta * 180 / kPi;
  const double vt = std::hypot(t.s.u, t.s.v);
  std::printf("  steady turn, F = %.3f N: G = %.3f N m gives curvature %.6f 1/m at u = %.4f, v = %.4f m/s,"
              " r = %.5f rad/s (V = %.4f m/s, G / V^2 = %.2f N s^2), side-slip beta = %.3f deg\n",
              F, G, t.curvature, t.s.u, t.s.v, t.s.r, vt, G / (vt * vt), beta_deg);
  EXPECT_NEAR(t.curvature, target, 1e-6);
  EXPECT_LT(t.drift, 1e-8);  // it is a steady state
  EXPECT_GT(std::abs(beta_deg), 5);
  EXPECT_LT(std::abs(beta_deg), 15);
  EXPECT_LT(t.beta, 0);  // left turn (G > 0, r > 0): the velocity points outside the bow
}

// ---------------------------------------------------------------------------
// Current.

TEST(Current, ZeroThrustVehicleAtRestDriftsWithTheWater) {
  // Current along +x, vehicle at rest heading +x: the relative surge obeys the
  // still-water decay, so u(t) = vc - vc / (1 + k vc t).
  const double vc = 0.5, k = -paper().X_uu / paper().m_u();
  const vh::Integrator integ(paper(), vh::Current::uniform(vc, 0));
  vh::State s;
  double prev = 0, worst = 0;
  for (int n = 1; n <= 3000; ++n) {
    s = integ.advance(s, {}, kH);
    const double t = n * kH;
    ASSERT_GT(s.u, prev);
    ASSERT_LT(s.u, vc);
    worst = std::max(worst, std::abs(s.u - (vc - vc / (1 + k * vc * t))));
    prev = s.u;
  }
  std::printf("  at rest in a 0.5 m/s current: u(600 s) = %.4f m/s, x = %.1f m, max |u - analytic| = %.2e\n", s.u,
              s.x, worst);
  EXPECT_LT(worst, 1e-9);
  EXPECT_GT(s.x, 0);
  EXPECT_EQ(s.v, 0);
  EXPECT_EQ(s.r, 0);

  // From any direction. The approach is not monotone for every direction:
  // with the water arriving from astern the vehicle moves backwards through
  // it, which is directionally unstable (the Munk moment turns it round), and
  // the stand-in's X_vv > 0 briefly feeds surge from sway. So this asserts
  // the end result: the vehicle moves with the water, downstream.
  for (int deg = 0; deg < 360; deg += 15) {
    const double a = deg * kPi / 180, cx = vc * std::cos(a), cy = vc * std::sin(a);
    const vh::Integrator any(paper(), vh::Current::uniform(cx, cy));
    vh::State q;
    for (int n = 1; n <= 3000; ++n) q = any.advance(q, {}, kH);
    const double ex = q.u * std::cos(q.psi) - q.v * std::sin(q.psi), ey = q.u * std::sin(q.psi) + q.v * std::cos(q.psi);
    const double rel = std::hypot(ex - cx, ey - cy);
    if (deg % 45 == 0) {
      std::printf("  current setting %3d deg off the initial heading: |over-ground velocity - current| 0.5 -> %.4f m/s after 600 s,"
                  " heading %.3f rad\n", deg, rel, q.psi);
    }
    EXPECT_LT(rel, 0.25 * vc) << deg;
    EXPECT_GT(q.x * cx + q.y * cy, 0.5 * 600 * vc * vc) << deg;  // carried downstream
  }
}

TEST(Current, UniformCurrentOnlyTranslatesTheStillWaterMotion) {
  // Eq. (2) holds for the velocity relative to the water, so in a uniform
  // current the track is the still-water track carried along by the water.
  const double cx = 0.4, cy = -0.25;
  const vh::Integrator still(paper()), moving(paper(), vh::Current::uniform(cx, cy));
  const vh::Input in{200, 90};
  vh::State a{0, 0, 0.2, 1.2, 0, 0};
  vh::State b = a;
  const Eigen::Vector2d c0 = vh::to_body(b.psi, cx, cy);
  b.u += c0.x();
  b.v += c0.y();
  double worst = 0;
  for (int n = 1; n <= 300; ++n) {
    a = still.advance(a, in, kH);
    b = moving.advance(b, in, kH);
    const double t = n * kH;
    const Eigen::Vector2d c = vh::to_body(b.psi, cx, cy);
    worst = std::max({worst, std::abs(b.x - (a.x + cx * t)), std::abs(b.y - (a.y + cy * t)), std::abs(b.psi - a.psi),
                      std::abs(b.u - c.x() - a.u), std::abs(b.v - c.y() - a.v), std::abs(b.r - a.r)});
  }
  std::printf("  uniform current vs still water + drift over 60 s (turning): max difference %.2e\n", worst);
  EXPECT_LT(worst, 1e-7);
}

TEST(Current, RelativeVelocityObeysEquationTwoInAShearField) {
  // In a non-uniform field the body-frame current changes along the track;
  // differentiating nu_r = nu - R^T V_c(p) numerically along the integrated
  // trajectory must give eq. (2) evaluated at nu_r.
  const vh::Params& p = paper();
  const vh::Current cur = vh::Current::linear(0.2, 0.1, 0, 0, 0.004, -0.01, 0.006, -0.002);
  const vh::Integrator integ(p, cur, 1e-4);
  const vh::Input in{180, -70};
  auto relative = [&](const vh::State& s) {
    const vh::CurrentSample c = cur.at(s.x, s.y);
    const Eigen::Vector2d b = vh::to_body(s.psi, c.vx, c.vy);
    return Eigen::Vector2d(s.u - b.x(), s.v - b.y());
  };
  const double e = 1e-3;  // central difference; its error is O(e^2)
  vh::State s{5, -3, 0.7, 1.4, 0.1, 0.05};
  double worst = 0;
  for (int n = 1; n <= 20; ++n) {
    const vh::State minus = integ.advance(s, in, 1.0 - e);
    s = integ.advance(minus, in, e);
    const vh::State plus = integ.advance(s, in, e);
    const Eigen::Vector2d rp = relative(plus), rm = relative(minus), r0 = relative(s);
    const double ur_dot = (rp.x() - rm.x()) / (2 * e), vr_dot = (rp.y() - rm.y()) / (2 * e);
    const double ur_eq = (in.F - vh::d_u(p, r0.x(), r0.y())) / p.m_u();
    const double vr_eq = -(p.m_ur() * r0.x() * s.r + vh::d_v(p, r0.x(), r0.y())) / p.m_v();
    worst = std::max({worst, std::abs(ur_dot - ur_eq), std::abs(vr_dot - vr_eq)});
    ASSERT_NEAR(ur_dot, ur_eq, 1e-6) << "t = " << n;
    ASSERT_NEAR(vr_dot, vr_eq, 1e-6) << "t = " << n;
  }
  std::printf("  shear current: |d(nu_r)/dt - eq. (2)| <= %.2e along 20 s\n", worst);
}

TEST(Current, GridInterpolatesBilinearlyAndHoldsItsEdges) {
  // A linear field sampled on a grid is reproduced exactly inside it.
  vh::CurrentGrid g;
  g.x0 = -100;
  g.y0 = 50;
  g.dx = 25;
  g.dy = 40;
  g.nx = 9;
  g.ny = 6;
  auto fx = [](double x, double y) { return 0.3 + 0.001 * x - 0.002 * y; };
  auto fy = [](double x, double y) { return -0.1 + 0.0005 * x + 0.003 * y; };
  for (int j = 0; j < g.ny; ++j) {
    for (int i = 0; i < g.nx; ++i) {
      g.vx.push_back(fx(g.x0 + i * g.dx, g.y0 + j * g.dy));
      g.vy.push_back(fy(g.x0 + i * g.dx, g.y0 + j * g.dy));
    }
  }
  const vh::Current c = vh::Current::grid(g);
  for (double x : {-100.0, -63.2, 0.0, 17.5, 99.9, 100.0}) {
    for (double y : {50.0, 77.7, 200.0, 249.0, 250.0}) {
      const vh::CurrentSample s = c.at(x, y);
      EXPECT_NEAR(s.vx, fx(x, y), 1e-12);
      EXPECT_NEAR(s.vy, fy(x, y), 1e-12);
      if (x < 100 && y < 250) {
        EXPECT_NEAR(s.dvx_dx, 0.001, 1e-12);
        EXPECT_NEAR(s.dvx_dy, -0.002, 1e-12);
        EXPECT_NEAR(s.dvy_dx, 0.0005, 1e-12);
        EXPECT_NEAR(s.dvy_dy, 0.003, 1e-12);
      }
    }
  }
  // Outside: the edge value, no gradient across the edge.
  const vh::CurrentSample out = c.at(500, 10);
  EXPECT_NEAR(out.vx, fx(100, 50), 1e-12);
  EXPECT_EQ(out.dvx_dx, 0);
  EXPECT_EQ(out.dvy_dy, 0);
  // The same vehicle run in the grid and in the analytic field agrees.
  const vh::Current lin = vh::Current::linear(fx(0, 0), fy(0, 0), 0, 0, 0.001, -0.002, 0.0005, 0.003);
  const vh::Integrator a(paper(), c), b(paper(), lin);
  vh::State sa{-50, 100, 0.3, 1.5, 0, 0}, sb = sa;
  for (int n = 0; n < 200; ++n) sa = a.advance(sa, {100, 30}, kH), sb = b.advance(sb, {100, 30}, kH);
  EXPECT_LT(max_diff(sa, sb), 1e-9);
}

// ---------------------------------------------------------------------------
// Vehicle and current files.

fs::path scratch(const std::string& name, const std::string& text) {
  const fs::path dir = fs::temp_directory_path() / "shoal_vehicle_test";
  fs::create_directories(dir);
  const fs::path p = dir / name;
  std::ofstream(p) << text;
  return p;
}

const char* kGood =
    "name: probe\n"         // 1
    "stand_in: true\n"      // 2
    "m: 2200\n"             // 3
    "Iz: 2000\n"            // 4
    "X_udot: -234\n"        // 5
    "Y_vdot: -1696\n"       // 6
    "N_rdot: -1610\n"       // 7
    "X_uu: -30.3\n"         // 8
    "X_vv: 417\n"           // 9
    "Y_uv: -787\n"          // 10
    "Y_r: 925\n"            // 11
    "Y_vv: -394\n"          // 12
    "N_uv: -228\n"          // 13
    "N_vv: 0\n"             // 14
    "N_ur: -1934\n"         // 15
    "max_speed: 3.0\n";     // 16

std::string replace_line(const std::string& text, const std::string& key, const std::string& line) {
  std::string out;
  std::size_t pos = 0;
  while (pos < text.size()) {
    const std::size_t end = text.find('\n', pos);
    std::string l = text.substr(pos, end - pos);
    if (l.rfind(key + ":", 0) == 0) l = line;
    if (!l.empty()) out += l + '\n';
    pos = end + 1;
  }
  return out;
}

struct Refusal {
  std::string text;
  int line;
  std::string must_mention;
};

TEST(VehicleFile, GoodFileLoadsAndEqualsTheShippedOne) {
  const vh::Params p = vh::load_params(scratch("good.yaml", kGood).string());
  EXPECT_EQ(p.name, "probe");
  EXPECT_EQ(p.source, scratch("good.yaml", kGood).string());
  EXPECT_EQ(p.N_ur, paper().N_ur);
  EXPECT_EQ(p.Y_vv, paper().Y_vv);
  EXPECT_EQ(p.max_speed, paper().max_speed);
}

TEST(VehicleFile, BadFilesAreOneInputErrorNamingFileLineAndKey) {
  const std::string g = kGood;
  const Refusal cases[] = {
      {g + "X_uv: 3\n", 17, "unknown key 'X_uv'"},
      {replace_line(g, "m", ""), 1, "missing key 'm'"},
      {replace_line(g, "m", "m: 0"), 3, "m = 0"},
      {replace_line(g, "m", "m: -2200"), 3, "must be > 0"},
      {replace_line(g, "Iz", "Iz: -1"), 4, "Iz"},
      {replace_line(g, "X_udot", "X_udot: 2200"), 5, "m_u"},
      {replace_line(g, "Y_vdot", "Y_vdot: 5000"), 6, "m_v"},
      {replace_line(g, "N_rdot", "N_rdot: 2000"), 7, "m_r"},
      {replace_line(g, "X_uu", "X_uu: 30.3"), 8, "X_uu"},
      {replace_line(g, "Y_vv", "Y_vv: 394"), 12, "Y_vv"},
      {replace_line(g, "Y_uv", "Y_uv: heavy"), 10, "'Y_uv' must be a number, not 'heavy'"},
      {replace_line(g, "Y_uv", "Y_uv: 1e3x"), 10, "'Y_uv' must be a number"},
      {replace_line(g, "N_ur", "N_ur: .nan"), 15, "N_ur"},
      {replace_line(g, "N_ur", "N_ur: [1, 2]"), 15, "N_ur"},
      {replace_line(g, "stand_in", "stand_in: maybe"), 2, "stand_in"},
      {replace_line(g, "stand_in", ""), 1, "missing key 'stand_in'"},
      {g + "m: 2300\n", 17, "duplicate key 'm' (first on line 3)"},
      // The top speed bounds what the controllers may ask for: required, no default.
      {replace_line(g, "max_speed", ""), 1, "missing key 'max_speed'"},
      {replace_line(g, "max_speed", "max_speed: 0"), 16, "max_speed = 0 m/s must be > 0"},
      {"m: [1, 2\n", 2, "YAML syntax error"},
      {"- 1\n- 2\n", 1, "expected a mapping"},
  };
  int k = 0;
  for (const auto& c : cases) {
    const fs::path f = scratch("bad" + std::to_string(k++) + ".yaml", c.text);
    try {
      vh::load_params(f.string());
      ADD_FAILURE() << "accepted: " << c.text;
    } catch (const shoal::InputError& e) {
      EXPECT_EQ(e.file(), f.string());
      EXPECT_EQ(e.line(), c.line) << e.what();
      EXPECT_NE(std::string(e.what()).find(c.must_mention), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(f.string() + ":" + std::to_string(c.line) + ":"), std::string::npos)
          << e.what();
    }
  }
  EXPECT_THROW(vh::load_params("/nonexistent/vehicle.yaml"), shoal::InputError);
}

TEST(CurrentFile, KindsParseAndBadOnesAreRefusedWithTheirLine) {
  const vh::Current u = vh::load_current(scratch("u.yaml", "kind: uniform\nvelocity: [0.3, -0.1]\n").string());
  EXPECT_EQ(u.kind(), vh::Current::Kind::Uniform);
  EXPECT_EQ(u.at(1e3, -1e3).vx, 0.3);
  const vh::Current l = vh::load_current(
      scratch("l.yaml", "kind: linear\nvelocity: [0.1, 0]\norigin: [10, 0]\ngradient: [[0, 0.01], [0, 0]]\n").string());
  EXPECT_NEAR(l.at(10, 20).vx, 0.3, 1e-15);
  const vh::Current gr = vh::load_current(
      scratch("g.yaml", "kind: grid\norigin: [0, 0]\nspacing: [10, 10]\nvx: [[0, 1, 2], [1, 2, 3]]\n"
                        "vy: [[0, 0, 0], [0, 0, 0]]\n")
          .string());
  EXPECT_EQ(gr.kind(), vh::Current::Kind::Grid);
  EXPECT_NEAR(gr.at(15, 5).vx, 2.0, 1e-15);
  EXPECT_EQ(vh::load_current(scratch("n.yaml", "kind: none\n").string()).kind(), vh::Current::Kind::None);

  const Refusal cases[] = {
      {"kind: uniform\nvelocity: [0.3]\n", 2, "velocity"},
      {"kind: uniform\nvelocity: [0.3, 1]\nspeed: 2\n", 3, "unknown key 'speed'"},
      {"kind: swirl\n", 1, "unknown current kind 'swirl'"},
      {"kind: grid\norigin: [0, 0]\nspacing: [10, 10]\nvx: [[0, 1, 2],\n     [1, 2]]\nvy: [[0, 0, 0], [0, 0, 0]]\n", 5,
       "3 values"},
      {"kind: grid\norigin: [0, 0]\nspacing: [10, -1]\nvx: [[0, 1], [1, 2]]\nvy: [[0, 0], [0, 0]]\n", 3, "spacing"},
      {"kind: grid\norigin: [0, 0]\nspacing: [10, 10]\nvx: [[0, 1], [1, 2]]\nvy: [[0, 0], [0, 0], [0, 0]]\n", 5,
       "rows"},
  };
  int k = 0;
  for (const auto& c : cases) {
    const fs::path f = scratch("badc" + std::to_string(k++) + ".yaml", c.text);
    try {
      vh::load_current(f.string());
      ADD_FAILURE() << "accepted: " << c.text;
    } catch (const shoal::InputError& e) {
      EXPECT_EQ(e.file(), f.string());
      EXPECT_EQ(e.line(), c.line) << e.what();
      EXPECT_NE(std::string(e.what()).find(c.must_mention), std::string::npos) << e.what();
    }
  }
}

}  // namespace
