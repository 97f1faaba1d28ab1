// The report module: covered share against analytic values and a brute-force
// reference; the mission figure rendered, read back and checked pixel-wise.
#include <gtest/gtest.h>

#include <cairo.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>
#include <sstream>

#include "common/input_error.h"
#include "report/coverage.h"
#include "report/figure.h"
#include "support/sampled_coverage.h"

namespace shoal::report {
namespace {

namespace fs = std::filesystem;
using Area = std::vector<Point>;

Area rect(double x0, double y0, double x1, double y1) { return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}; }

// ---------------------------------------------------------------- coverage

TEST(ReportCoverage, StraightTrackAcrossARectangleCoversItsSwathShare) {
  const Area area = rect(0, 0, 100, 50);
  // On the grid's half-cell centres the band |y - 25| <= 10 holds exactly 20 rows.
  const auto c = coverage_counts(area, {}, {}, {Polyline{{{-10, 25}, {110, 25}}}}, 20.0);
  EXPECT_EQ(c.countable, 5000);
  EXPECT_EQ(c.covered, 2000);
  EXPECT_DOUBLE_EQ(c.share(), 0.4);
  // Off the grid: within one cell row's share (1/50) of the analytic 0.4.
  for (double y : {25.3, 24.77, 19.01}) {
    const double s = covered_share(area, {}, {}, {Polyline{{{-10, y}, {110, y}}}}, 20.0);
    EXPECT_NEAR(s, 0.4, 1.0 / 50) << y;
  }
  // A slanted track, swath 20: the band's area inside the rectangle is analytic.
  // From (0, 15) to (100, 35): perpendicular width 20 -> vertical width 20 / cos(a).
  const double a = std::atan2(20.0, 100.0);
  const double s = covered_share(area, {}, {}, {Polyline{{{-50, 5}, {150, 45}}}}, 20.0);
  EXPECT_NEAR(s, 20.0 / std::cos(a) * 100.0 / 5000.0, 0.01);
}

TEST(ReportCoverage, LanesCoveringTheRectangleGiveOne) {
  const Area area = rect(0, 0, 100, 50);
  Polyline mower;
  for (int k = 0; k < 5; ++k) {  // lanes at y = 5, 15, ..., 45, swath 10, U-turns outside
    const double y = 5 + 10 * k;
    if (k % 2 == 0) mower.points.push_back({-5, y}), mower.points.push_back({105, y});
    else mower.points.push_back({105, y}), mower.points.push_back({-5, y});
  }
  EXPECT_DOUBLE_EQ(covered_share(area, {}, {}, {mower}, 10.0), 1.0);
  // Three vehicles sharing the lanes between them: the union counts.
  std::vector<Polyline> three{Polyline{{{-5, 5}, {105, 5}, {105, 15}, {-5, 15}}},
                              Polyline{{{-5, 25}, {105, 25}}}, Polyline{{{-5, 35}, {105, 35}, {105, 45}, {-5, 45}}}};
  EXPECT_DOUBLE_EQ(covered_share(area, {}, {}, three, 10.0), 1.0);
  // Lanes 12 m apart with a 10 m swath leave 2 m gaps: 4 gaps of 2 rows out of 50.
  Polyline sparse{{{-5, 5}, {105, 5}, {105, 17}, {-5, 17}, {-5, 29}, {105, 29}, {105, 41}, {-5, 41}}};
  EXPECT_DOUBLE_EQ(covered_share(area, {}, {}, {sparse}, 10.0), (50.0 - 2 - 2 - 2 - 4) / 50.0);
}

TEST(ReportCoverage, ObstaclesLeaveTheDenominator) {
  const Area area = rect(0, 0, 100, 50);
  const Polyline full{{{-5, 5}, {105, 5}, {105, 15}, {-5, 15}, {-5, 25}, {105, 25}, {105, 35}, {-5, 35}, {-5, 45},
                       {105, 45}}};
  // A square obstacle of 20 x 20 m removes exactly 400 cells.
  const std::vector<Point> square = {{10, 10}, {30, 10}, {30, 30}, {10, 30}};
  auto c = coverage_counts(area, {}, {square}, {full}, 10.0);
  EXPECT_EQ(c.countable, 4600);
  EXPECT_EQ(c.covered, 4600);
  // The band |y - 25| <= 10 (rows 15.5 .. 34.5) meets the square in 15 rows x 20 columns.
  c = coverage_counts(area, {}, {square}, {Polyline{{{-10, 25}, {110, 25}}}}, 20.0);
  EXPECT_EQ(c.countable, 4600);
  EXPECT_EQ(c.covered, 2000 - 300);
  // A circle of radius 10 inside the band: about pi * 100 cells leave both counts.
  c = coverage_counts(area, {Circle{50, 25, 10}}, {}, {Polyline{{{-10, 25}, {110, 25}}}}, 20.0);
  const double disc = std::numbers::pi * 100;
  EXPECT_NEAR(double(c.countable), 5000 - disc, 12);
  EXPECT_EQ(5000 - c.countable, 2000 - c.covered);  // every removed cell was in the band
  EXPECT_NEAR(c.share(), (2000 - disc) / (5000 - disc), 0.003);
  // An area entirely inside an obstacle counts nothing.
  EXPECT_EQ(covered_share(area, {Circle{50, 25, 100}}, {}, {full}, 10.0), 0.0);
}

TEST(ReportCoverage, TracksOutsideCoverNothing) {
  const Area area = rect(0, 0, 100, 50);
  EXPECT_EQ(covered_share(area, {}, {}, {}, 20.0), 0.0);
  EXPECT_EQ(covered_share(area, {}, {}, {Polyline{}}, 20.0), 0.0);
  EXPECT_EQ(covered_share(area, {}, {}, {Polyline{{{-10, 70}, {110, 70}}}}, 20.0), 0.0);  // 10 m clear above
  EXPECT_EQ(covered_share(area, {}, {}, {Polyline{{{-30, -30}, {-30, 80}, {130, 80}}}}, 20.0), 0.0);
  // Just reaching in: from y = 59.4 the swath reaches 49.4, the top row's centres (49.5) only.
  EXPECT_DOUBLE_EQ(covered_share(area, {}, {}, {Polyline{{{-10, 59.4}, {110, 59.4}}}}, 20.0), 100.0 / 5000);
}

TEST(ReportCoverage, OnePointTrackIsADisc) {
  const Area area = rect(0, 0, 100, 100);
  const auto c = coverage_counts(area, {}, {}, {Polyline{{{50, 50}}}}, 40.0);
  EXPECT_NEAR(double(c.covered), std::numbers::pi * 400, 15);
}

// Independent reference: every cell against every segment.
CoverageCounts brute_force(const Area& area, const std::vector<Circle>& circles,
                           const std::vector<std::vector<Point>>& polys, const std::vector<Polyline>& tracks,
                           double swath, double cell) {
  auto pip = [](const std::vector<Point>& p, double x, double y) {
    bool in = false;
    for (std::size_t i = 0, j = p.size() - 1; i < p.size(); j = i++)
      if ((p[i][1] > y) != (p[j][1] > y) && x < p[i][0] + (y - p[i][1]) * (p[j][0] - p[i][0]) / (p[j][1] - p[i][1]))
        in = !in;
    return in;
  };
  double xmin = 1e300, ymin = 1e300, xmax = -1e300, ymax = -1e300;
  for (const Point& p : area)
    xmin = std::min(xmin, p[0]), xmax = std::max(xmax, p[0]), ymin = std::min(ymin, p[1]), ymax = std::max(ymax, p[1]);
  const long nx = long(std::max(1.0, std::ceil((xmax - xmin) / cell)));
  const long ny = long(std::max(1.0, std::ceil((ymax - ymin) / cell)));
  const double r2 = swath * swath / 4;
  CoverageCounts c;
  for (long j = 0; j < ny; ++j)
    for (long i = 0; i < nx; ++i) {
      const double x = xmin + (i + 0.5) * cell, y = ymin + (j + 0.5) * cell;
      if (!pip(area, x, y)) continue;
      bool blocked = false;
      for (const Circle& o : circles) blocked |= (x - o.x) * (x - o.x) + (y - o.y) * (y - o.y) <= o.r * o.r;
      for (const auto& p : polys) blocked |= pip(p, x, y);
      if (blocked) continue;
      ++c.countable;
      bool hit = false;
      for (const Polyline& t : tracks) {
        for (std::size_t k = 0; k < t.points.size() && !hit; ++k) {
          const Point& a = t.points[k];
          const Point& b = t.points[k + 1 < t.points.size() ? k + 1 : k];
          const double dx = b[0] - a[0], dy = b[1] - a[1], l2 = dx * dx + dy * dy;
          double u = l2 > 0 ? ((x - a[0]) * dx + (y - a[1]) * dy) / l2 : 0;
          u = std::clamp(u, 0.0, 1.0);
          const double qx = a[0] + u * dx - x, qy = a[1] + u * dy - y;
          hit = qx * qx + qy * qy <= r2;
        }
        if (hit) break;
      }
      c.covered += hit;
    }
  return c;
}

TEST(ReportCoverage, EqualsTheCellByCellReferenceOnRandomInstances) {
  std::mt19937_64 rng(20261213);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  for (int trial = 0; trial < 40; ++trial) {
    // A non-convex area (an L with a notch), random obstacles and random walks.
    const double W = 40 + 80 * U(rng), H = 30 + 60 * U(rng);
    const Area area = {{0, 0}, {W, 0}, {W, 0.4 * H}, {0.6 * W, 0.4 * H}, {0.6 * W, H}, {0.2 * W, H}, {0.3 * W, 0.7 * H},
                       {0, H}};
    std::vector<Circle> circles;
    for (int k = 0; k < 2; ++k) circles.push_back({W * U(rng), H * U(rng), 2 + 8 * U(rng)});
    std::vector<std::vector<Point>> polys;
    const double px = W * U(rng), py = H * U(rng);
    polys.push_back({{px, py}, {px + 12, py + 3}, {px + 5, py + 14}});
    std::vector<Polyline> tracks(1 + trial % 3);
    for (auto& t : tracks) {
      double x = -10 + (W + 20) * U(rng), y = -10 + (H + 20) * U(rng);
      const int n = 1 + int(30 * U(rng));
      for (int k = 0; k < n; ++k) {
        t.points.push_back({x, y});
        const double step = (k % 7 == 3) ? 0.0 : 0.3 + 15 * U(rng);  // some repeated points
        const double a = 2 * std::numbers::pi * U(rng);
        x += step * std::cos(a), y += step * std::sin(a);
      }
    }
    const double swath = 0.5 + 20 * U(rng);
    const double cell = (trial % 4 == 0) ? 1.0 : 0.4 + 2 * U(rng);
    const auto got = coverage_counts(area, circles, polys, tracks, swath, cell);
    const auto want = brute_force(area, circles, polys, tracks, swath, cell);
    EXPECT_EQ(got.countable, want.countable) << "trial " << trial;
    EXPECT_EQ(got.covered, want.covered) << "trial " << trial;
  }
}

// Dense smooth tracks as a simulator writes them (0.3 m steps, slowly turning,
// with jitter of a few centimetres): consecutive segments are swept together
// under one chord, and the result must still equal the cell-by-cell one.
TEST(ReportCoverage, EqualsTheReferenceOnDenseSmoothTracks) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  for (int trial = 0; trial < 12; ++trial) {
    const Area area = {{0, 0}, {90, 5}, {80, 60}, {10, 55}};
    const std::vector<Circle> circles{{45, 30, 6}};
    std::vector<Polyline> tracks(2);
    const double jitter = (trial % 3) * 0.02;  // 0, 2 and 4 cm
    for (auto& t : tracks) {
      double x = 90 * U(rng), y = 60 * U(rng), psi = 2 * std::numbers::pi * U(rng);
      const double turn = (U(rng) - 0.5) * 0.05;  // rad per step: radii from ~12 m up
      for (int k = 0; k < 1500; ++k) {
        t.points.push_back({x + jitter * (U(rng) - 0.5), y + jitter * (U(rng) - 0.5)});
        psi += turn + 0.01 * (U(rng) - 0.5);
        x += 0.3 * std::cos(psi), y += 0.3 * std::sin(psi);
      }
    }
    const double swath = 2 + 12 * U(rng), cell = trial % 2 ? 1.0 : 0.5 + U(rng);
    const auto got = coverage_counts(area, circles, {}, tracks, swath, cell);
    const auto want = brute_force(area, circles, {}, tracks, swath, cell);
    EXPECT_EQ(got.countable, want.countable) << "trial " << trial;
    EXPECT_EQ(got.covered, want.covered) << "trial " << trial;
    EXPECT_GT(got.covered, 0) << "trial " << trial;
  }
}

TEST(ReportCoverage, RefusesBadInput) {
  const Area area = rect(0, 0, 100, 50);
  EXPECT_THROW(covered_share({{0, 0}, {1, 1}}, {}, {}, {}, 10), InputError);
  EXPECT_THROW(covered_share(area, {}, {}, {}, 0.0), InputError);
  EXPECT_THROW(covered_share(area, {}, {}, {}, 10, 0.0), InputError);
  EXPECT_THROW(covered_share(area, {Circle{1, 1, -1}}, {}, {}, 10), InputError);
  EXPECT_THROW(covered_share(area, {}, {{{0, 0}, {1, 0}}}, {}, 10), InputError);
  EXPECT_THROW(covered_share(area, {}, {}, {Polyline{{{0, NAN}}}}, 10), InputError);
  EXPECT_THROW(covered_share(rect(0, 0, 1e5, 1e5), {}, {}, {}, 10, 1.0), InputError);  // 1e10 cells
}

// 10 vehicles x 10^5 samples (h = 0.2 s at 1.5 m/s) over a 2 km square,
// swath 40 m, lanes with a slow weave and 1 cm jitter: the chord merging of
// mark_chain at scale, against the independent lattice estimate of
// support/sampled_coverage.h (4 m pitch, every segment stamped). The
// lanes' swaths touch, so what stays uncovered is the weave's strips along
// the left and right borders and the corners of the turns: a share a little
// under 1 that both must agree on.
TEST(ReportCoverage, ManyLongTracksAgreeWithAnIndependentRaster) {
  const Area area = rect(0, 0, 2000, 2000);
  std::vector<Polyline> tracks(10);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> J(-0.005, 0.005);
  for (std::size_t v = 0; v < tracks.size(); ++v) {
    auto& p = tracks[v].points;
    p.reserve(100000);
    double x = 20 + 40 * v, y = 20, dir = 1;
    for (int k = 0; k < 100000; ++k) {
      p.push_back({x + 2 * std::sin(y / 50) + J(rng), y + J(rng)});
      y += 0.3 * dir;
      if (y > 1980 || y < 20) dir = -dir, x += 400;
    }
  }
  const double s = covered_share(area, {}, {}, tracks, 40.0);
  const double reference = shoal::test::sampled_covered_share(area, {}, {}, tracks, 40.0, 4.0);
  std::printf("[ measure  ] 1e6 segments, swath 40 m, 4e6 cells: share %.5f, reference (4 m lattice) %.5f\n", s,
              reference);
  EXPECT_NEAR(s, reference, 0.0005);  // 0.99903 and 0.99920
  EXPECT_LT(s, 0.9998);               // about 4000 m2 stay uncovered
  EXPECT_GT(s, 0.998);
}

// ---------------------------------------------------------------- figure

// A synthetic mission after the paper's Sec. IV: three AUVs in left formation
// on the first line, an obstacle bypassed asynchronously (leader on the right),
// re-formation to the right, a U-turn at the border and gathering in left
// formation for the next line. Geometry only, no dynamics.
struct Synthetic {
  static constexpr double kSpeed = 1.5, kR = 35, kS1 = 450;
  static constexpr Circle kObstacle{210, 42, 18};

  static double smooth(double a, double b, double x) {
    const double t = std::clamp((x - a) / (b - a), 0.0, 1.0);
    return t * t * (3 - 2 * t);
  }
  static double bump(double x, double c, double w, double a) {
    return std::abs(x - c) < w ? a * 0.5 * (1 + std::cos(std::numbers::pi * (x - c) / w)) : 0.0;
  }
  // Centre line: lane 1 east at y = 40, half circle, lane 2 west at y = 110.
  static void centre(double s, double& x, double& y, double& tx, double& ty) {
    const double s2 = kS1 + std::numbers::pi * kR;
    if (s <= kS1) {
      x = 20 + s, y = 40, tx = 1, ty = 0;
    } else if (s <= s2) {
      const double th = -std::numbers::pi / 2 + (s - kS1) / kR;
      x = 470 + kR * std::cos(th), y = 40 + kR + kR * std::sin(th), tx = -std::sin(th), ty = std::cos(th);
    } else {
      x = 470 - (s - s2), y = 40 + 2 * kR, tx = -1, ty = 0;
    }
  }
  // Vehicle v when the leader is at arc length s: 6 m per rank behind, 10 m
  // per rank on the left (left formation) or right (right formation).
  static Point pos(std::size_t v, double s) {
    const double sv = s - 6.0 * v;
    double x, y, tx, ty;
    centre(sv, x, y, tx, ty);
    const double s2 = kS1 + std::numbers::pi * kR;
    const double side = 1 - 2 * smooth(290, 340, sv) + 2 * smooth(s2, s2 + 60, sv);  // +1 left, -1 right
    double lat = 10.0 * v * side;
    if (sv < kS1) lat += v == 0 ? -bump(x, 210, 60, 30) : bump(x, 210, 60, 20 + 2.0 * v);
    return {x - ty * lat, y + tx * lat};
  }
  static double heading(std::size_t v, double s) {
    const Point a = pos(v, s - 0.25), b = pos(v, s + 0.25);
    return std::atan2(b[1] - a[1], b[0] - a[0]);
  }

  static FigureInput input() {
    FigureInput in;
    in.title = "Synthetic survey: three AUVs, one obstacle";
    in.area = rect(0, 0, 520, 150);
    in.circles = {kObstacle};
    in.vehicle_names = {"AUV0", "AUV1", "AUV2"};
    in.tracks.resize(3);
    for (double t = 0; t <= 520; t += 0.2)
      for (std::size_t v = 0; v < 3; ++v) in.tracks[v].points.push_back(pos(v, kSpeed * t));
    const std::vector<std::pair<double, std::vector<std::string>>> modes = {
        {60, {"PFL", "KLF", "KLF"}}, {140, {"OA", "OA", "OFA"}}, {210, {"G", "G", "G"}},
        {280, {"PFR", "KRF", "KRF"}}, {480, {"PFL", "KLF", "KLF"}}};
    for (const auto& [t, m] : modes) {
      FigureInput::Snapshot snap{t, {}, m};
      for (std::size_t v = 0; v < 3; ++v) {
        const Point p = pos(v, kSpeed * t);
        snap.poses.push_back({p[0], p[1], heading(v, kSpeed * t)});
      }
      in.snapshots.push_back(snap);
    }
    return in;
  }
};

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

struct Png {
  cairo_surface_t* s = nullptr;
  explicit Png(const fs::path& p) : s(cairo_image_surface_create_from_png(p.c_str())) {}
  ~Png() { cairo_surface_destroy(s); }
  bool ok() const { return cairo_surface_status(s) == CAIRO_STATUS_SUCCESS; }
  int width() const { return cairo_image_surface_get_width(s); }
  int height() const { return cairo_image_surface_get_height(s); }
  std::array<int, 3> rgb(int x, int y) const {
    const unsigned char* d = cairo_image_surface_get_data(s);
    const std::uint32_t v = *reinterpret_cast<const std::uint32_t*>(d + y * cairo_image_surface_get_stride(s) + 4 * x);
    return {int((v >> 16) & 255), int((v >> 8) & 255), int(v & 255)};
  }
  bool is(int x, int y, std::array<double, 3> c, int tol = 3) const {
    if (x < 0 || y < 0 || x >= width() || y >= height()) return false;
    const auto p = rgb(x, y);
    for (int k = 0; k < 3; ++k)
      if (std::abs(p[k] - int(std::lround(255 * c[k]))) > tol) return false;
    return true;
  }
  // Any pixel of colour c within `r` pixels of (x, y).
  bool near(double x, double y, std::array<double, 3> c, int r = 4) const {
    for (int dy = -r; dy <= r; ++dy)
      for (int dx = -r; dx <= r; ++dx)
        if (is(int(std::lround(x)) + dx, int(std::lround(y)) + dy, c)) return true;
    return false;
  }
};

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

TEST(ReportFigure, RendersSvgAndPngWithTracksAndObstacleWhereExpected) {
  const fs::path dir = fresh_dir("shoal_report_test");
  const FigureInput in = Synthetic::input();
  const fs::path svg = dir / "mission.svg", png = dir / "mission.png";
  render_figure(in, svg.string(), png.string(), 1400);
  ASSERT_TRUE(fs::exists(svg));
  ASSERT_TRUE(fs::exists(png));
  EXPECT_GT(fs::file_size(svg), 1000u);
  EXPECT_GT(fs::file_size(png), 1000u);
  const std::string text = slurp(svg);
  EXPECT_EQ(text.rfind("<?xml", 0), 0u);
  EXPECT_NE(text.find("<svg"), std::string::npos);
  EXPECT_NE(text.find("</svg>"), std::string::npos);
  for (const auto& e : fs::directory_iterator(dir))  // no temporaries left over
    EXPECT_TRUE(e.path() == svg || e.path() == png) << e.path();

  const Png img(png);
  ASSERT_TRUE(img.ok());
  EXPECT_EQ(img.width(), 1400);
  const FigureFrame f = figure_frame(in, 1400);
  EXPECT_EQ(img.height(), f.height);

  // Each track's colour on its own lane of the first line (y = 40, 50, 60),
  // sampled at x = 40 .. 130 m: a label may hide a few, not most.
  for (std::size_t v = 0; v < 3; ++v) {
    int found = 0;
    for (double x = 40; x <= 130; x += 10) {
      const auto p = f.to_pixel(x, 40 + 10.0 * v);
      found += img.near(p[0], p[1], track_colour(v), 2);
    }
    EXPECT_GE(found, 7) << "vehicle " << v;
    // And not on another vehicle's lane: the lanes are 10 m (~22 px) apart.
    const auto q = f.to_pixel(85, 40 + 10.0 * ((v + 1) % 3));
    EXPECT_FALSE(img.near(q[0], q[1], track_colour(v), 2)) << "vehicle " << v;
  }
  // Obstacle grey inside the circle, white-ish outside the survey area.
  int grey = 0, probes = 0;
  const Circle o = Synthetic::kObstacle;
  for (double a = 0; a < 2 * std::numbers::pi; a += std::numbers::pi / 6)
    for (double rr : {0.0, 0.3, 0.6}) {
      const auto p = f.to_pixel(o.x + rr * o.r * std::cos(a), o.y + rr * o.r * std::sin(a));
      grey += img.is(int(p[0]), int(p[1]), obstacle_fill());
      ++probes;
    }
  EXPECT_GE(grey, probes * 2 / 3);
  const auto outside = f.to_pixel(-20, -15);  // in the padding, off all tracks
  EXPECT_TRUE(img.is(int(outside[0]), int(outside[1]), {1, 1, 1}));

  if (const char* example = std::getenv("SHOAL_REPORT_EXAMPLE")) {  // for looking at it
    render_figure(in, std::string(example) + ".svg", std::string(example) + ".png", 1400);
  }
}

TEST(ReportFigure, PngWidthIsTheRequestedOne) {
  const fs::path dir = fresh_dir("shoal_report_test_width");
  const FigureInput in = Synthetic::input();
  render_figure(in, (dir / "a.svg").string(), (dir / "a.png").string(), 640);
  const Png img(dir / "a.png");
  ASSERT_TRUE(img.ok());
  EXPECT_EQ(img.width(), 640);
  EXPECT_EQ(img.height(), figure_frame(in, 640).height);
}

TEST(ReportFigure, AreaAloneAndEmptySnapshotsRender) {
  const fs::path dir = fresh_dir("shoal_report_test_empty");
  FigureInput in;
  in.area = {{-5, -5}, {5, -5}, {0, 8}};
  in.snapshots = {{10.0, {}, {}}};
  render_figure(in, (dir / "e.svg").string(), (dir / "e.png").string(), 400);
  const Png img(dir / "e.png");
  ASSERT_TRUE(img.ok());
  EXPECT_EQ(img.width(), 400);
}

TEST(ReportFigure, FailingOutputPathIsAnInputErrorAndLeavesNoFile) {
  const fs::path dir = fresh_dir("shoal_report_test_fail");
  const FigureInput in = Synthetic::input();
  const fs::path missing = dir / "no" / "such" / "folder";
  EXPECT_THROW(render_figure(in, (missing / "m.svg").string(), (dir / "m.png").string()), InputError);
  EXPECT_THROW(render_figure(in, (dir / "m.svg").string(), (missing / "m.png").string()), InputError);
  try {
    render_figure(in, (dir / "m.svg").string(), (missing / "m.png").string());
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), (missing / "m.png").string());
  }
  std::size_t entries = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    (void)e;
    ++entries;
  }
  EXPECT_EQ(entries, 0u);  // neither the SVG nor the PNG nor a temporary
}

TEST(ReportFigure, RefusesInconsistentInput) {
  const fs::path dir = fresh_dir("shoal_report_test_bad");
  const std::string svg = (dir / "b.svg").string(), png = (dir / "b.png").string();
  FigureInput in = Synthetic::input();
  in.tracks.pop_back();
  EXPECT_THROW(render_figure(in, svg, png), InputError);
  in = Synthetic::input();
  in.snapshots[2].modes.pop_back();
  EXPECT_THROW(render_figure(in, svg, png), InputError);
  in = Synthetic::input();
  in.area.resize(2);
  EXPECT_THROW(render_figure(in, svg, png), InputError);
  in = Synthetic::input();
  in.snapshots[0].poses[0][2] = NAN;
  EXPECT_THROW(render_figure(in, svg, png), InputError);
  EXPECT_THROW(render_figure(Synthetic::input(), svg, png, 50), InputError);
  EXPECT_THROW(render_figure(Synthetic::input(), svg, svg), InputError);
  EXPECT_TRUE(fs::is_empty(dir));
}

}  // namespace
}  // namespace shoal::report
