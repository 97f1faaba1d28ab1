#include "report/coverage.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "common/input_error.h"

namespace shoal::report {
namespace {

constexpr std::uint8_t kCountable = 1;  // inside the area, outside obstacles
constexpr std::uint8_t kCovered = 2;    // within the swath of some track
constexpr double kMaxCells = 4e8;

bool finite(const Point& p) { return std::isfinite(p[0]) && std::isfinite(p[1]); }

void check_points(const std::vector<Point>& pts, const char* what) {
  for (const Point& p : pts)
    if (!finite(p)) throw InputError("", 0, fmt::format("{}: non-finite coordinate", what));
}

struct Grid {
  double x0 = 0, y0 = 0, cell = 1;
  std::int64_t nx = 0, ny = 0;
  std::vector<std::uint8_t> state;

  double xc(std::int64_t i) const { return x0 + (double(i) + 0.5) * cell; }
  double yc(std::int64_t j) const { return y0 + (double(j) + 0.5) * cell; }
  double inv_cell = 1;
  // First column (row) index whose cell centre is >= v, or nx (ny) if none;
  // 0 if all are. An estimate corrected against the very centres the counting
  // uses, so exact; no libm call (this is on the per-row path).
  std::int64_t first_x_at_or_after(double v) const { return first_at_or_after(v, x0, nx); }
  std::int64_t first_y_at_or_after(double v) const { return first_at_or_after(v, y0, ny); }
  std::int64_t first_at_or_after(double v, double origin, std::int64_t n) const {
    const double u = std::clamp((v - origin) * inv_cell - 0.5, -1.0, double(n));
    std::int64_t k = std::int64_t(u);
    k += (double(k) < u);
    k = std::clamp<std::int64_t>(k, 0, n);
    while (k > 0 && origin + (double(k - 1) + 0.5) * cell >= v) --k;
    while (k < n && origin + (double(k) + 0.5) * cell < v) ++k;
    return k;
  }
  std::uint8_t* row(std::int64_t j) { return state.data() + j * nx; }
};

// Cells of row j whose centres lie inside the polygon (even-odd): spans
// [c_2k, c_2k+1) between sorted edge crossings of the row's centre line.
template <class F>
void polygon_row_spans(const Grid& g, const std::vector<Point>& poly, std::int64_t j,
                       std::vector<double>& crossings, F&& span) {
  const double y = g.yc(j);
  crossings.clear();
  const std::size_t n = poly.size();
  for (std::size_t k = 0; k < n; ++k) {
    const Point& a = poly[k];
    const Point& b = poly[(k + 1) % n];
    if ((a[1] > y) != (b[1] > y)) crossings.push_back(a[0] + (y - a[1]) * (b[0] - a[0]) / (b[1] - a[1]));
  }
  std::sort(crossings.begin(), crossings.end());
  for (std::size_t k = 0; k + 1 < crossings.size(); k += 2) {
    const std::int64_t lo = std::max<std::int64_t>(0, g.first_x_at_or_after(crossings[k]));
    const std::int64_t hi = std::min<std::int64_t>(g.nx, g.first_x_at_or_after(crossings[k + 1]));
    if (lo < hi) span(lo, hi);
  }
}

void row_range(const Grid& g, double ylo, double yhi, std::int64_t& j0, std::int64_t& j1) {
  j0 = std::max<std::int64_t>(0, g.first_y_at_or_after(ylo) - 1);
  j1 = std::min<std::int64_t>(g.ny, g.first_y_at_or_after(yhi) + 1);
}

// Exact squared distance from (px, py) to segment AB.
inline double dist2_to_segment(double px, double py, const Point& a, const Point& b) {
  const double dx = b[0] - a[0], dy = b[1] - a[1];
  const double l2 = dx * dx + dy * dy;
  const double t = l2 > 0 ? std::clamp(((px - a[0]) * dx + (py - a[1]) * dy) / l2, 0.0, 1.0) : 0.0;
  const double qx = a[0] + t * dx - px, qy = a[1] + t * dy - py;
  return qx * qx + qy * qy;
}

// A chord AB with what each row needs precomputed: the x-interval of points
// of a row within R of the chord (the capsule's meet with the row) is the
// hull of its meets with the two end discs and with the band
// {0 <= t <= 1, |s| <= R} (t the projection parameter, s the signed offset,
// both linear in x on a row). Near-axis-parallel chords (|dx| or |dy| below
// `flat`) are treated as parallel: the error is below `flat`.
struct Chord {
  double ax, ay, bx, by, dx, dy, l;
  bool horizontal, vertical;
  double kt = 0, wt = 0, ks = 0, wsr = 0;
  Chord(const Point& a, const Point& b, double flat)
      : ax(a[0]), ay(a[1]), bx(b[0]), by(b[1]), dx(b[0] - a[0]), dy(b[1] - a[1]), l(std::hypot(dx, dy)),
        horizontal(std::abs(dy) < flat), vertical(std::abs(dx) < flat) {
    if (!vertical) kt = dy / dx, wt = l * l / dx;
    if (!horizontal) ks = dx / dy, wsr = std::abs(l / dy);
  }
  bool row(double y, double R, double& lo, double& hi) const {
    constexpr double inf = std::numeric_limits<double>::infinity();
    lo = inf, hi = -inf;
    const double R2 = R * R;
    for (int k = 0; k < 2; ++k) {
      const double cx = k ? bx : ax, d = y - (k ? by : ay);
      const double h2 = R2 - d * d;
      if (h2 < 0) continue;
      const double h = std::sqrt(h2);
      lo = std::min(lo, cx - h), hi = std::max(hi, cx + h);
    }
    if (l > 0 && !(horizontal && vertical)) {
      const double ey = y - ay;
      double xa = -inf, xb = inf;
      bool ok = true;
      if (!vertical) {
        const double e1 = ax - ey * kt, e2 = e1 + wt;
        xa = std::min(e1, e2), xb = std::max(e1, e2);
      } else {
        ok = ey * dy >= 0 && ey * dy <= l * l;  // t depends on y only
      }
      if (!horizontal) {
        const double c = ax + ey * ks, w = R * wsr;
        xa = std::max(xa, c - w), xb = std::min(xb, c + w);
      } else {
        ok = ok && std::abs(ey) <= R;  // s depends on y only
      }
      if (ok && xa <= xb) lo = std::min(lo, xa), hi = std::max(hi, xb);
    }
    return lo <= hi;
  }
};

constexpr std::size_t kMaxChain = 32;  // segments merged under one chord at most

// Are points p[s+1 .. e-1] all within eps of the chord p[s] p[e]?
bool chain_fits(const std::vector<Point>& p, std::size_t s, std::size_t e, double eps2) {
  for (std::size_t k = s + 1; k < e; ++k)
    if (dist2_to_segment(p[k][0], p[k][1], p[s], p[e]) > eps2) return false;
  return true;
}

// Marks the cells within r of the polyline p[s .. e] (a disc when s == e).
// Its points lie within eps of the chord p[s] p[e], so (the polyline being a
// connected curve between the chord's ends, every chord point is within eps
// of it too) the swept set lies between the chord's capsules of radius
// r - eps and r + eps. Per row: centres inside the inner interval are
// covered, centres outside the outer one are not, and the few centres in
// between get the exact distance to each segment. Rounding in the intervals
// is far below eps, so the result equals testing every cell against every
// segment.
void mark_chain(Grid& g, const std::vector<Point>& p, std::size_t s, std::size_t e, double r, double eps) {
  const Chord c(p[s], p[e], 1e-3 * eps);
  const double r2 = r * r, rin = r - eps, rout = r + eps;
  const std::int64_t j0 = std::max<std::int64_t>(0, g.first_y_at_or_after(std::min(c.ay, c.by) - rout));
  const std::int64_t j1 = std::min<std::int64_t>(g.ny, g.first_y_at_or_after(std::max(c.ay, c.by) + rout));
  auto exact = [&](double x, double y) {
    if (s == e) return dist2_to_segment(x, y, p[s], p[s]) <= r2;
    for (std::size_t k = s; k < e; ++k)
      if (dist2_to_segment(x, y, p[k], p[k + 1]) <= r2) return true;
    return false;
  };
  for (std::int64_t j = j0; j < j1; ++j) {
    const double y = g.yc(j);
    double olo, ohi, ilo, ihi;
    if (!c.row(y, rout, olo, ohi)) continue;
    const std::int64_t o0 = std::max<std::int64_t>(0, g.first_x_at_or_after(olo));
    const std::int64_t o1 = std::min<std::int64_t>(g.nx, g.first_x_at_or_after(std::nextafter(ohi, HUGE_VAL)));
    if (o0 >= o1) continue;
    std::int64_t i0 = o1, i1 = o1;  // inner run [i0, i1), empty by default
    if (c.row(y, rin, ilo, ihi)) {
      i0 = std::clamp(g.first_x_at_or_after(ilo), o0, o1);
      i1 = std::clamp(g.first_x_at_or_after(std::nextafter(ihi, HUGE_VAL)), i0, o1);
    }
    std::uint8_t* row = g.row(j);
    for (std::int64_t i = o0; i < i0; ++i)
      if (row[i] == kCountable && exact(g.xc(i), y)) row[i] |= kCovered;
    for (std::int64_t i = i0; i < i1; ++i) row[i] |= kCovered;
    for (std::int64_t i = i1; i < o1; ++i)
      if (row[i] == kCountable && exact(g.xc(i), y)) row[i] |= kCovered;
  }
}

}  // namespace

CoverageCounts coverage_counts(const std::vector<Point>& area, const std::vector<Circle>& circles,
                               const std::vector<std::vector<Point>>& polygons,
                               const std::vector<Polyline>& tracks, double swath_width, double cell) {
  if (area.size() < 3) throw InputError("", 0, "coverage: the survey area needs at least 3 points");
  check_points(area, "coverage: survey area");
  if (!(std::isfinite(swath_width) && swath_width > 0))
    throw InputError("", 0, "coverage: swath width must be positive");
  if (!(std::isfinite(cell) && cell > 0)) throw InputError("", 0, "coverage: cell size must be positive");
  for (const Circle& c : circles)
    if (!(std::isfinite(c.x) && std::isfinite(c.y) && std::isfinite(c.r) && c.r > 0))
      throw InputError("", 0, "coverage: obstacle circle needs finite centre and positive radius");
  for (const auto& p : polygons) {
    if (p.size() < 3) throw InputError("", 0, "coverage: obstacle polygon needs at least 3 points");
    check_points(p, "coverage: obstacle polygon");
  }
  for (const Polyline& t : tracks) check_points(t.points, "coverage: track");

  Grid g;
  g.cell = cell;
  g.inv_cell = 1.0 / cell;
  double xmin = area[0][0], xmax = xmin, ymin = area[0][1], ymax = ymin;
  for (const Point& p : area) {
    xmin = std::min(xmin, p[0]);
    xmax = std::max(xmax, p[0]);
    ymin = std::min(ymin, p[1]);
    ymax = std::max(ymax, p[1]);
  }
  g.x0 = xmin;
  g.y0 = ymin;
  const double fnx = std::max(1.0, std::ceil((xmax - xmin) / cell));
  const double fny = std::max(1.0, std::ceil((ymax - ymin) / cell));
  if (fnx * fny > kMaxCells)
    throw InputError("", 0,
                     fmt::format("coverage: {:.0f} x {:.0f} cells of {} m exceed the limit of 4e8; use a larger cell",
                                 fnx, fny, cell));
  g.nx = std::int64_t(fnx);
  g.ny = std::int64_t(fny);
  g.state.assign(std::size_t(g.nx * g.ny), 0);

  std::vector<double> crossings;
  crossings.reserve(64);
  for (std::int64_t j = 0; j < g.ny; ++j) {
    std::uint8_t* row = g.row(j);
    polygon_row_spans(g, area, j, crossings, [&](std::int64_t lo, std::int64_t hi) {
      std::fill(row + lo, row + hi, kCountable);
    });
  }
  for (const auto& poly : polygons) {
    double pylo = poly[0][1], pyhi = pylo;
    for (const Point& p : poly) {
      pylo = std::min(pylo, p[1]);
      pyhi = std::max(pyhi, p[1]);
    }
    std::int64_t j0, j1;
    row_range(g, pylo, pyhi, j0, j1);
    for (std::int64_t j = j0; j < j1; ++j) {
      std::uint8_t* row = g.row(j);
      polygon_row_spans(g, poly, j, crossings, [&](std::int64_t lo, std::int64_t hi) {
        std::fill(row + lo, row + hi, std::uint8_t(0));
      });
    }
  }
  for (const Circle& c : circles) {
    std::int64_t j0, j1;
    row_range(g, c.y - c.r, c.y + c.r, j0, j1);
    for (std::int64_t j = j0; j < j1; ++j) {
      const double d = g.yc(j) - c.y;
      if (d * d > c.r * c.r) continue;
      const double h = std::sqrt(c.r * c.r - d * d);
      std::int64_t i0 = std::max<std::int64_t>(0, g.first_x_at_or_after(c.x - h) - 1);
      std::int64_t i1 = std::min<std::int64_t>(g.nx - 1, g.first_x_at_or_after(c.x + h));
      std::uint8_t* row = g.row(j);
      for (std::int64_t i = i0; i <= i1; ++i) {
        const double e = g.xc(i) - c.x;
        if (e * e + d * d <= c.r * c.r) row[i] = 0;
      }
    }
  }

  // Tracks: runs of up to kMaxChain segments that stay within eps of their
  // chord are swept as one (see mark_chain); eps is a few hundredths of a
  // cell, so the undecided strip a row must test exactly is thin.
  const double r = 0.5 * swath_width;
  const double eps = std::min(0.03 * cell, 0.25 * r), eps2 = eps * eps;
  for (const Polyline& t : tracks) {
    const auto& p = t.points;
    if (p.size() == 1) mark_chain(g, p, 0, 0, r, eps);
    for (std::size_t s = 0; s + 1 < p.size();) {
      std::size_t e = s + 1;
      while (e + 1 < p.size() && e + 1 - s <= kMaxChain && chain_fits(p, s, e + 1, eps2)) ++e;
      mark_chain(g, p, s, e, r, eps);
      s = e;
    }
  }

  CoverageCounts out;
  for (std::uint8_t s : g.state) {
    out.countable += (s & kCountable);
    out.covered += (s == (kCountable | kCovered));
  }
  return out;
}

double covered_share(const std::vector<Point>& area, const std::vector<Circle>& circles,
                     const std::vector<std::vector<Point>>& polygons, const std::vector<Polyline>& tracks,
                     double swath_width, double cell) {
  return coverage_counts(area, circles, polygons, tracks, swath_width, cell).share();
}

}  // namespace shoal::report
