#include "report/figure.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <memory>
#include <numbers>
#include <system_error>

#include <cairo-svg.h>
#include <cairo.h>
#include <fmt/format.h>

#include "common/input_error.h"

namespace shoal::report {
namespace {

// Logical canvas, in SVG points; the PNG is the same drawing scaled.
constexpr double kW = 800;
constexpr double kMarginL = 66, kMarginR = 20, kMarginB = 52, kTitleH = 34;
constexpr double kLegendRowH = 18, kLegendGap = 8;
constexpr double kMaxPlotH = 640;
constexpr double kTitleFont = 14, kAxisFont = 11, kTickFont = 10, kLegendFont = 10, kLabelFont = 9.5;
constexpr double kTrackWidth = 1.6, kGlyphLen = 10, kGlyphWidth = 7;
constexpr double kGridCell = 4;  // occupancy grid for label placement
constexpr std::size_t kMaxNamed = 12;  // vehicles named in the legend and labels
const char* const kFontFamily = "DejaVu Sans";

struct Rgb {
  double r, g, b;
};
// Tableau 10 without its grey (grey is the obstacles' colour).
constexpr Rgb kPalette[] = {{0.122, 0.467, 0.706}, {1.000, 0.498, 0.055}, {0.173, 0.627, 0.173},
                            {0.839, 0.153, 0.157}, {0.580, 0.404, 0.741}, {0.549, 0.337, 0.294},
                            {0.890, 0.467, 0.761}, {0.737, 0.741, 0.133}, {0.090, 0.745, 0.812}};
constexpr std::size_t kPaletteSize = sizeof(kPalette) / sizeof(kPalette[0]);
constexpr Rgb kObstacleFill{0.70, 0.70, 0.70};
constexpr Rgb kObstacleEdge{0.40, 0.40, 0.40};
constexpr Rgb kAreaFill{0.945, 0.965, 0.985};
constexpr Rgb kAreaEdge{0.15, 0.15, 0.15};
constexpr Rgb kBlack{0, 0, 0};

Rgb palette(std::size_t i) { return kPalette[i % kPaletteSize]; }

struct Box {
  double x0, y0, x1, y1;
  double w() const { return x1 - x0; }
  double h() const { return y1 - y0; }
  bool inside(const Box& o) const { return x0 >= o.x0 && y0 >= o.y0 && x1 <= o.x1 && y1 <= o.y1; }
  double overlap(const Box& o) const {
    const double w = std::min(x1, o.x1) - std::max(x0, o.x0);
    const double h = std::min(y1, o.y1) - std::max(y0, o.y0);
    return w > 0 && h > 0 ? w * h : 0.0;
  }
};

struct Span {
  std::string text;
  Rgb colour;
  bool bold;
  double dx;  // offset from the line start
};
struct TextLine {
  std::vector<Span> spans;
};
struct Label {
  Box box;
  std::vector<TextLine> lines;
  bool leader = false;
  double lx0 = 0, ly0 = 0, lx1 = 0, ly1 = 0;  // leader line
};
struct LegendItem {
  enum Kind { Track, Obstacle, Area, Note } kind;
  std::size_t vehicle = 0;
  std::string text;
  double x = 0, y = 0;  // swatch left, baseline centre
};

struct Layout {
  double W = kW, H = 0;
  Box plot{};
  double xmin = 0, ymin = 0, xmax = 0, ymax = 0, s = 1;
  double step = 1;
  int decimals = 0;
  std::vector<double> xticks, yticks;
  std::vector<LegendItem> legend;
  std::vector<Label> labels;
  double X(double x) const { return plot.x0 + (x - xmin) * s; }
  double Y(double y) const { return plot.y1 - (y - ymin) * s; }
};

// --- cairo helpers --------------------------------------------------------

struct CairoDeleter {
  void operator()(cairo_t* c) const { cairo_destroy(c); }
  void operator()(cairo_surface_t* s) const { cairo_surface_destroy(s); }
  void operator()(cairo_font_options_t* o) const { cairo_font_options_destroy(o); }
};
using CairoPtr = std::unique_ptr<cairo_t, CairoDeleter>;
using SurfacePtr = std::unique_ptr<cairo_surface_t, CairoDeleter>;
using FontOptionsPtr = std::unique_ptr<cairo_font_options_t, CairoDeleter>;

// The same unhinted metrics on every surface, so one layout fits both outputs.
void setup_text(cairo_t* cr) {
  FontOptionsPtr o(cairo_font_options_create());
  cairo_font_options_set_hint_metrics(o.get(), CAIRO_HINT_METRICS_OFF);
  cairo_font_options_set_hint_style(o.get(), CAIRO_HINT_STYLE_NONE);
  cairo_font_options_set_antialias(o.get(), CAIRO_ANTIALIAS_GRAY);
  cairo_set_font_options(cr, o.get());
}
void font(cairo_t* cr, double size, bool bold = false) {
  cairo_select_font_face(cr, kFontFamily, CAIRO_FONT_SLANT_NORMAL,
                         bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
}
double text_width(cairo_t* cr, const std::string& s) {
  cairo_text_extents_t e;
  cairo_text_extents(cr, s.c_str(), &e);
  return e.x_advance;
}
void colour(cairo_t* cr, Rgb c, double alpha = 1.0) { cairo_set_source_rgba(cr, c.r, c.g, c.b, alpha); }
// Text with its anchor: ax 0 left, 0.5 centre, 1 right; baseline at y.
void text_at(cairo_t* cr, const std::string& s, double x, double y, double ax = 0.0) {
  cairo_move_to(cr, x - ax * text_width(cr, s), y);
  cairo_show_text(cr, s.c_str());
}

// --- numbers -------------------------------------------------------------

double nice_ceil(double v) {
  const double e = std::pow(10.0, std::floor(std::log10(v)));
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0})
    if (m * e >= v * (1 - 1e-9)) return m * e;
  return 10 * e;
}
int tick_decimals(double step) {
  int d = 0;
  while (d < 6 && std::abs(step * std::pow(10.0, d) - std::round(step * std::pow(10.0, d))) > 1e-6) ++d;
  return d;
}
std::string number(double v, int decimals) {
  std::string s = fmt::format("{:.{}f}", v, decimals);
  if (s.find_first_not_of("-0.") == std::string::npos) s = decimals > 0 ? fmt::format("{:.{}f}", 0.0, decimals) : "0";
  return s;
}
std::string time_text(double t) {
  if (std::abs(t - std::round(t)) < 1e-6) return fmt::format("t = {:.0f} s", t);
  return fmt::format("t = {:.1f} s", t);
}

// --- validation ----------------------------------------------------------

bool finite(const Point& p) { return std::isfinite(p[0]) && std::isfinite(p[1]); }

void validate(const FigureInput& in, int png_width) {
  auto bad = [](const std::string& what) { throw InputError("", 0, "figure: " + what); };
  if (in.area.size() < 3) bad("the survey area needs at least 3 points");
  for (const Point& p : in.area)
    if (!finite(p)) bad("survey area: non-finite coordinate");
  for (const Circle& c : in.circles)
    if (!(std::isfinite(c.x) && std::isfinite(c.y) && std::isfinite(c.r) && c.r > 0))
      bad("obstacle circle needs a finite centre and a positive radius");
  for (const auto& poly : in.polygons) {
    if (poly.size() < 3) bad("obstacle polygon needs at least 3 points");
    for (const Point& p : poly)
      if (!finite(p)) bad("obstacle polygon: non-finite coordinate");
  }
  const std::size_t n = in.vehicle_names.size();
  if (in.tracks.size() != n)
    bad(fmt::format("{} tracks for {} vehicle names (one track per vehicle)", in.tracks.size(), n));
  for (const Polyline& t : in.tracks)
    for (const Point& p : t.points)
      if (!finite(p)) bad("track: non-finite coordinate");
  for (const auto& snap : in.snapshots) {
    if (!std::isfinite(snap.t)) bad("snapshot time is not finite");
    if (snap.poses.size() != n || snap.modes.size() != n)
      bad(fmt::format("snapshot at t = {}: {} poses and {} modes for {} vehicles", snap.t, snap.poses.size(),
                      snap.modes.size(), n));
    for (const auto& p : snap.poses)
      if (!(std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2])))
        bad(fmt::format("snapshot at t = {}: non-finite pose", snap.t));
  }
  if (png_width < 200 || png_width > 16384) bad(fmt::format("png width {} outside [200, 16384]", png_width));
}

// --- layout --------------------------------------------------------------

// Occupancy of the canvas by things a label should not hide, with a summed
// area table for box queries.
class Occupancy {
 public:
  Occupancy(double W, double H)
      : nx_(int(std::ceil(W / kGridCell)) + 1), ny_(int(std::ceil(H / kGridCell)) + 1),
        cost_(std::size_t(nx_) * ny_, 0.f) {}

  void mark(double x, double y, float w) {
    const int i = int(x / kGridCell), j = int(y / kGridCell);
    if (i < 0 || j < 0 || i >= nx_ || j >= ny_) return;
    float& c = cost_[std::size_t(j) * nx_ + i];
    c = std::max(c, w);
  }
  void mark_segment(double x0, double y0, double x1, double y1, float w) {
    const double len = std::hypot(x1 - x0, y1 - y0);
    const int n = int(len / (0.5 * kGridCell)) + 1;
    for (int k = 0; k <= n; ++k) {
      const double t = double(k) / n;
      mark(x0 + t * (x1 - x0), y0 + t * (y1 - y0), w);
    }
  }
  void mark_box(const Box& b, float w) {
    for (double y = b.y0; y <= b.y1 + kGridCell; y += kGridCell)
      for (double x = b.x0; x <= b.x1 + kGridCell; x += kGridCell) mark(std::min(x, b.x1), std::min(y, b.y1), w);
  }
  template <class Inside>
  void mark_region(const Box& b, float w, Inside&& inside) {
    for (int j = std::max(0, int(b.y0 / kGridCell)); j < std::min(ny_, int(b.y1 / kGridCell) + 1); ++j)
      for (int i = std::max(0, int(b.x0 / kGridCell)); i < std::min(nx_, int(b.x1 / kGridCell) + 1); ++i)
        if (inside((i + 0.5) * kGridCell, (j + 0.5) * kGridCell)) {
          float& c = cost_[std::size_t(j) * nx_ + i];
          c = std::max(c, w);
        }
  }
  void finish() {
    sat_.assign(std::size_t(nx_ + 1) * (ny_ + 1), 0.0);
    for (int j = 0; j < ny_; ++j)
      for (int i = 0; i < nx_; ++i)
        sat_[idx(i + 1, j + 1)] = cost_[std::size_t(j) * nx_ + i] + sat_[idx(i, j + 1)] + sat_[idx(i + 1, j)] -
                                  sat_[idx(i, j)];
  }
  double sum(const Box& b) const {
    const int i0 = std::clamp(int(b.x0 / kGridCell), 0, nx_), i1 = std::clamp(int(b.x1 / kGridCell) + 1, 0, nx_);
    const int j0 = std::clamp(int(b.y0 / kGridCell), 0, ny_), j1 = std::clamp(int(b.y1 / kGridCell) + 1, 0, ny_);
    return sat_[idx(i1, j1)] - sat_[idx(i0, j1)] - sat_[idx(i1, j0)] + sat_[idx(i0, j0)];
  }

 private:
  std::size_t idx(int i, int j) const { return std::size_t(j) * (nx_ + 1) + i; }
  int nx_, ny_;
  std::vector<float> cost_;
  std::vector<double> sat_;
};

bool inside_polygon(const std::vector<std::array<double, 2>>& poly, double x, double y) {
  bool in = false;
  for (std::size_t k = 0, m = poly.size() - 1; k < poly.size(); m = k++) {
    const auto& a = poly[k];
    const auto& b = poly[m];
    if ((a[1] > y) != (b[1] > y) && x < a[0] + (y - a[1]) * (b[0] - a[0]) / (b[1] - a[1])) in = !in;
  }
  return in;
}

// Does segment (x0, y0)-(x1, y1) meet box b? (Liang-Barsky clipping.)
bool segment_hits_box(double x0, double y0, double x1, double y1, const Box& b) {
  double t0 = 0, t1 = 1;
  const double dx = x1 - x0, dy = y1 - y0;
  const double p[4] = {-dx, dx, -dy, dy};
  const double q[4] = {x0 - b.x0, b.x1 - x0, y0 - b.y0, b.y1 - y0};
  for (int k = 0; k < 4; ++k) {
    if (p[k] == 0) {
      if (q[k] < 0) return false;
    } else {
      const double t = q[k] / p[k];
      if (p[k] < 0) t0 = std::max(t0, t);
      else t1 = std::min(t1, t);
      if (t0 > t1) return false;
    }
  }
  return true;
}

double box_distance(const Box& a, const Box& b) {
  const double dx = std::max({0.0, a.x0 - b.x1, b.x0 - a.x1});
  const double dy = std::max({0.0, a.y0 - b.y1, b.y0 - a.y1});
  return std::hypot(dx, dy);
}

// Vehicle glyph: a triangle pointing along the heading, in canvas units.
std::array<std::array<double, 2>, 3> glyph(const Layout& L, const std::array<double, 3>& pose) {
  const double cx = L.X(pose[0]), cy = L.Y(pose[1]);
  const double ux = std::cos(pose[2]), uy = -std::sin(pose[2]);  // canvas y points down
  const double nx = -uy, ny = ux;
  const double f = 0.6 * kGlyphLen, b = 0.4 * kGlyphLen, w = 0.5 * kGlyphWidth;
  return {{{cx + f * ux, cy + f * uy}, {cx - b * ux + w * nx, cy - b * uy + w * ny},
           {cx - b * ux - w * nx, cy - b * uy - w * ny}}};
}

Box group_box(const Layout& L, const FigureInput::Snapshot& s) {
  Box g{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
        -std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
  for (const auto& p : s.poses) {
    g.x0 = std::min(g.x0, L.X(p[0]));
    g.x1 = std::max(g.x1, L.X(p[0]));
    g.y0 = std::min(g.y0, L.Y(p[1]));
    g.y1 = std::max(g.y1, L.Y(p[1]));
  }
  const double r = 0.6 * kGlyphLen;
  return {g.x0 - r, g.y0 - r, g.x1 + r, g.y1 + r};
}

Layout make_layout(const FigureInput& in, cairo_t* m) {
  Layout L;
  // Data bounds: everything drawn, padded so labels fit beside the border.
  double xmin = in.area[0][0], xmax = xmin, ymin = in.area[0][1], ymax = ymin;
  auto add = [&](double x, double y) {
    xmin = std::min(xmin, x);
    xmax = std::max(xmax, x);
    ymin = std::min(ymin, y);
    ymax = std::max(ymax, y);
  };
  for (const Point& p : in.area) add(p[0], p[1]);
  for (const Circle& c : in.circles) add(c.x - c.r, c.y - c.r), add(c.x + c.r, c.y + c.r);
  for (const auto& poly : in.polygons)
    for (const Point& p : poly) add(p[0], p[1]);
  for (const Polyline& t : in.tracks)
    for (const Point& p : t.points) add(p[0], p[1]);
  for (const auto& s : in.snapshots)
    for (const auto& p : s.poses) add(p[0], p[1]);
  double dx = xmax - xmin, dy = ymax - ymin;
  const double span = std::max({dx, dy, 1.0});
  const double pad = 0.07 * span;
  xmin -= pad, xmax += pad, ymin -= pad, ymax += pad;
  dx = xmax - xmin, dy = ymax - ymin;

  // Legend rows under the title: one entry per vehicle, the obstacles, the area.
  // Beyond kMaxNamed vehicles the legend names the first ones and counts the
  // rest (the palette cycles anyway); labels then count modes instead.
  const std::size_t n = in.vehicle_names.size();
  for (std::size_t v = 0; v < std::min(n, kMaxNamed); ++v)
    L.legend.push_back({LegendItem::Track, v, in.vehicle_names[v]});
  if (n > kMaxNamed) L.legend.push_back({LegendItem::Note, 0, fmt::format("+ {} more", n - kMaxNamed)});
  if (!in.circles.empty() || !in.polygons.empty()) L.legend.push_back({LegendItem::Obstacle, 0, "obstacle"});
  L.legend.push_back({LegendItem::Area, 0, "survey area"});
  font(m, kLegendFont);
  const double swatch = 22, sgap = 5, igap = 18;
  const double row_w = kW - kMarginL - kMarginR;
  std::vector<std::vector<std::size_t>> rows(1);
  std::vector<double> widths(1, 0.0);
  for (std::size_t k = 0; k < L.legend.size(); ++k) {
    const double lead = L.legend[k].kind == LegendItem::Note ? 0.0 : swatch + sgap;
    const double w = lead + text_width(m, L.legend[k].text);
    if (!rows.back().empty() && widths.back() + igap + w > row_w) rows.emplace_back(), widths.push_back(0.0);
    widths.back() += (rows.back().empty() ? 0 : igap) + w;
    rows.back().push_back(k);
  }
  for (std::size_t r = 0; r < rows.size(); ++r) {
    double x = kMarginL + 0.5 * (row_w - widths[r]);
    const double y = kTitleH + kLegendRowH * (r + 0.5);
    for (std::size_t k : rows[r]) {
      L.legend[k].x = x;
      L.legend[k].y = y;
      x += (L.legend[k].kind == LegendItem::Note ? 0.0 : swatch + sgap) + text_width(m, L.legend[k].text) + igap;
    }
  }
  const double plot_top = kTitleH + kLegendRowH * rows.size() + kLegendGap;

  // Equal aspect: one scale for both axes, the plot centred horizontally.
  const double plot_w_max = kW - kMarginL - kMarginR;
  L.s = std::min(plot_w_max / dx, kMaxPlotH / dy);
  const double pw = dx * L.s, ph = dy * L.s;
  L.plot = {kMarginL + 0.5 * (plot_w_max - pw), plot_top, kMarginL + 0.5 * (plot_w_max - pw) + pw, plot_top + ph};
  L.H = std::ceil(L.plot.y1 + kMarginB);
  L.xmin = xmin, L.xmax = xmax, L.ymin = ymin, L.ymax = ymax;

  // Ticks: a 1-2-2.5-5 step, about a dozen on the longer axis, >= 45 pt apart.
  L.step = nice_ceil(std::max(std::max(dx, dy) / 12, 45 / L.s));
  L.decimals = tick_decimals(L.step);
  for (double v = std::ceil(xmin / L.step) * L.step; v <= xmax + 1e-9 * span; v += L.step) L.xticks.push_back(v);
  for (double v = std::ceil(ymin / L.step) * L.step; v <= ymax + 1e-9 * span; v += L.step) L.yticks.push_back(v);

  // What labels should not cover.
  Occupancy occ(L.W, L.H);
  for (const Polyline& t : in.tracks)
    for (std::size_t k = 1; k < t.points.size(); ++k)
      occ.mark_segment(L.X(t.points[k - 1][0]), L.Y(t.points[k - 1][1]), L.X(t.points[k][0]), L.Y(t.points[k][1]),
                       4.f);
  for (std::size_t k = 0; k < in.area.size(); ++k) {
    const Point& a = in.area[k];
    const Point& b = in.area[(k + 1) % in.area.size()];
    occ.mark_segment(L.X(a[0]), L.Y(a[1]), L.X(b[0]), L.Y(b[1]), 2.f);
  }
  for (const Circle& c : in.circles) {
    const double cx = L.X(c.x), cy = L.Y(c.y), r = c.r * L.s;
    occ.mark_region({cx - r, cy - r, cx + r, cy + r}, 3.f,
                    [&](double x, double y) { return std::hypot(x - cx, y - cy) <= r + 1; });
  }
  for (const auto& poly : in.polygons) {
    std::vector<std::array<double, 2>> dp;
    Box b{1e300, 1e300, -1e300, -1e300};
    for (const Point& p : poly) {
      dp.push_back({L.X(p[0]), L.Y(p[1])});
      b = {std::min(b.x0, dp.back()[0]), std::min(b.y0, dp.back()[1]), std::max(b.x1, dp.back()[0]),
           std::max(b.y1, dp.back()[1])};
    }
    occ.mark_region(b, 3.f, [&](double x, double y) { return inside_polygon(dp, x, y); });
  }
  std::vector<Box> groups;
  for (const auto& s : in.snapshots) {
    groups.push_back(group_box(L, s));
    for (const auto& p : s.poses) {
      const double r = 0.6 * kGlyphLen + 2;
      occ.mark_box({L.X(p[0]) - r, L.Y(p[1]) - r, L.X(p[0]) + r, L.Y(p[1]) + r}, 40.f);
    }
  }
  occ.finish();

  // Labels: "t = 420 s" over the vehicles' names (their colour) and modes.
  const double pad_x = 5, pad_y = 3.5, line_h = kLabelFont * 1.3, max_line_w = 250;
  const Box inner{L.plot.x0 + 3, L.plot.y0 + 3, L.plot.x1 - 3, L.plot.y1 - 3};
  for (std::size_t si = 0; si < in.snapshots.size(); ++si) {
    const auto& snap = in.snapshots[si];
    if (snap.poses.empty()) continue;  // no vehicles: nothing to label
    Label lab;
    font(m, kLabelFont, true);
    lab.lines.push_back({{{time_text(snap.t), kBlack, true, 0.0}}});
    double w = text_width(m, lab.lines[0].spans[0].text);
    TextLine line;
    double x = 0;
    // Up to kMaxNamed vehicles: "AUV0 PFL, AUV1 KLF, ..."; more: "KLF 97, OA 3".
    std::vector<std::pair<std::string, std::string>> entries;  // (coloured name, mode)
    std::vector<std::size_t> entry_colour;
    if (n <= kMaxNamed) {
      for (std::size_t v = 0; v < n; ++v) entries.push_back({in.vehicle_names[v], snap.modes[v]}), entry_colour.push_back(v);
    } else {
      std::vector<std::pair<std::string, int>> counts;
      for (const std::string& mode : snap.modes) {
        auto it = std::find_if(counts.begin(), counts.end(), [&](const auto& c) { return c.first == mode; });
        if (it == counts.end()) counts.push_back({mode, 1});
        else ++it->second;
      }
      for (const auto& [mode, count] : counts) entries.push_back({"", fmt::format("{} {}", mode, count)});
    }
    for (std::size_t v = 0; v < entries.size(); ++v) {
      font(m, kLabelFont, true);
      const std::string name = entries[v].first;
      const double wn = name.empty() ? 0.0 : text_width(m, name + " ");
      font(m, kLabelFont, false);
      const std::string mode = entries[v].second + (v + 1 < entries.size() ? "," : "");
      const double wm = text_width(m, mode);
      const double sep = x > 0 ? text_width(m, " ") : 0.0;
      if (x > 0 && x + sep + wn + wm > max_line_w) {
        lab.lines.push_back(line);
        line = {};
        x = 0;
      }
      x += (x > 0 ? sep : 0.0);
      if (!name.empty()) line.spans.push_back({name, palette(entry_colour[v]), true, x});
      line.spans.push_back({mode, kBlack, false, x + wn});
      x += wn + wm;
      w = std::max(w, x);
    }
    if (!line.spans.empty()) lab.lines.push_back(line);
    const double bw = w + 2 * pad_x, bh = lab.lines.size() * line_h + 2 * pad_y;

    const Box& g = groups[si];
    const double gcx = 0.5 * (g.x0 + g.x1), gcy = 0.5 * (g.y0 + g.y1);
    static constexpr double dirs[][2] = {{0, -1}, {0, 1},    {1, 0},    {-1, 0},    {1, -1},   {-1, -1},
                                         {1, 1},  {-1, 1},   {0.5, -1}, {-0.5, -1}, {0.5, 1},  {-0.5, 1},
                                         {1, -0.5}, {1, 0.5}, {-1, -0.5}, {-1, 0.5}};
    double best = std::numeric_limits<double>::infinity();
    Box best_box{};
    double best_gap = 0;
    for (double gap : {6.0, 16.0, 30.0, 48.0, 70.0, 100.0, 140.0, 190.0}) {
      for (const auto& d : dirs) {
        const double cx = gcx + d[0] * (0.5 * g.w() + 0.5 * bw + gap);
        const double cy = gcy + d[1] * (0.5 * g.h() + 0.5 * bh + gap);
        const Box b{cx - 0.5 * bw, cy - 0.5 * bh, cx + 0.5 * bw, cy + 0.5 * bh};
        if (!b.inside(inner)) continue;
        // Occupancy under the box and a 4 pt margin: labels should not kiss lines.
        double score = occ.sum({b.x0 - 4, b.y0 - 4, b.x1 + 4, b.y1 + 4}) + 0.8 * gap;
        for (const Label& o : L.labels) {
          score += 50.0 * o.box.overlap(b);
          if (o.leader && segment_hits_box(o.lx0, o.ly0, o.lx1, o.ly1, b)) score += 2000;
        }
        // The label must read as this group's: its leader (approximated from
        // the box to the group centre) crosses no other label or group, and
        // no other group is nearer to the box than this one.
        const double px = std::clamp(gcx, b.x0, b.x1), py = std::clamp(gcy, b.y0, b.y1);
        const double own = box_distance(b, g);
        for (const Label& o : L.labels)
          if (segment_hits_box(px, py, gcx, gcy, o.box)) score += 2000;
        for (std::size_t oi = 0; oi < groups.size(); ++oi) {
          if (oi == si) continue;
          if (gap > 10 && segment_hits_box(px, py, gcx, gcy, groups[oi])) score += 2000;
          if (box_distance(b, groups[oi]) < own) score += 1000;
        }
        if (score < best) best = score, best_box = b, best_gap = gap;
      }
    }
    if (!std::isfinite(best)) {  // too big for any spot beside the group: clamp into the plot
      double x0 = std::clamp(gcx - 0.5 * bw, inner.x0, std::max(inner.x0, inner.x1 - bw));
      double y0 = std::clamp(g.y0 - bh - 6, inner.y0, std::max(inner.y0, inner.y1 - bh));
      best_box = {x0, y0, x0 + bw, y0 + bh};
      best_gap = 100;
    }
    lab.box = best_box;
    if (best_gap > 10) {
      // Leader line from the label's nearest edge point to the nearest vehicle.
      const double bx = std::clamp(gcx, best_box.x0, best_box.x1), by = std::clamp(gcy, best_box.y0, best_box.y1);
      double vx = gcx, vy = gcy, dbest = std::numeric_limits<double>::infinity();
      for (const auto& p : snap.poses) {
        const double d = std::hypot(L.X(p[0]) - bx, L.Y(p[1]) - by);
        if (d < dbest) dbest = d, vx = L.X(p[0]), vy = L.Y(p[1]);
      }
      const double len = std::hypot(bx - vx, by - vy);
      const double cut = 0.6 * kGlyphLen + 2;
      if (len > cut + 2) {
        lab.leader = true;
        lab.lx0 = bx, lab.ly0 = by;
        lab.lx1 = vx + (bx - vx) * cut / len, lab.ly1 = vy + (by - vy) * cut / len;
      }
    }
    L.labels.push_back(std::move(lab));
  }
  return L;
}

// --- drawing -------------------------------------------------------------

void path_polygon(cairo_t* cr, const Layout& L, const std::vector<Point>& poly) {
  cairo_move_to(cr, L.X(poly[0][0]), L.Y(poly[0][1]));
  for (std::size_t k = 1; k < poly.size(); ++k) cairo_line_to(cr, L.X(poly[k][0]), L.Y(poly[k][1]));
  cairo_close_path(cr);
}

void draw(cairo_t* cr, const Layout& L, const FigureInput& in) {
  setup_text(cr);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);

  cairo_save(cr);
  cairo_rectangle(cr, L.plot.x0, L.plot.y0, L.plot.w(), L.plot.h());
  cairo_clip(cr);

  // Survey area, then obstacles over it.
  path_polygon(cr, L, in.area);
  colour(cr, kAreaFill);
  cairo_fill_preserve(cr);
  colour(cr, kAreaEdge);
  cairo_set_line_width(cr, 1.2);
  const double dash[] = {6.0, 3.0};
  cairo_set_dash(cr, dash, 2, 0);
  cairo_stroke(cr);
  cairo_set_dash(cr, nullptr, 0, 0);
  cairo_set_line_width(cr, 0.8);
  for (const Circle& c : in.circles) {
    cairo_new_sub_path(cr);
    cairo_arc(cr, L.X(c.x), L.Y(c.y), c.r * L.s, 0, 2 * std::numbers::pi);
  }
  for (const auto& poly : in.polygons) path_polygon(cr, L, poly);
  colour(cr, kObstacleFill);
  cairo_fill_preserve(cr);
  colour(cr, kObstacleEdge);
  cairo_stroke(cr);

  // Tracks, thinned to points at least 0.4 pt apart on the canvas.
  cairo_set_line_width(cr, kTrackWidth);
  for (std::size_t v = 0; v < in.tracks.size(); ++v) {
    const auto& p = in.tracks[v].points;
    if (p.size() < 2) continue;
    double lx = L.X(p[0][0]), ly = L.Y(p[0][1]);
    cairo_move_to(cr, lx, ly);
    for (std::size_t k = 1; k < p.size(); ++k) {
      const double x = L.X(p[k][0]), y = L.Y(p[k][1]);
      if (k + 1 < p.size() && std::hypot(x - lx, y - ly) < 0.4) continue;
      cairo_line_to(cr, x, y);
      lx = x, ly = y;
    }
    colour(cr, palette(v));
    cairo_stroke(cr);
  }

  // Leader lines, vehicle glyphs, then the labels on top.
  cairo_set_line_width(cr, 0.6);
  for (const Label& lab : L.labels)
    if (lab.leader) {
      cairo_move_to(cr, lab.lx0, lab.ly0);
      cairo_line_to(cr, lab.lx1, lab.ly1);
      colour(cr, {0.3, 0.3, 0.3});
      cairo_stroke(cr);
    }
  for (const auto& snap : in.snapshots)
    for (std::size_t v = 0; v < snap.poses.size(); ++v) {
      const auto tri = glyph(L, snap.poses[v]);
      cairo_move_to(cr, tri[0][0], tri[0][1]);
      cairo_line_to(cr, tri[1][0], tri[1][1]);
      cairo_line_to(cr, tri[2][0], tri[2][1]);
      cairo_close_path(cr);
      colour(cr, palette(v));
      cairo_fill_preserve(cr);
      colour(cr, kBlack);
      cairo_set_line_width(cr, 0.7);
      cairo_stroke(cr);
    }
  const double pad_x = 5, pad_y = 3.5, line_h = kLabelFont * 1.3;
  for (const Label& lab : L.labels) {
    cairo_rectangle(cr, lab.box.x0, lab.box.y0, lab.box.w(), lab.box.h());
    cairo_set_source_rgba(cr, 1, 1, 1, 0.92);
    cairo_fill_preserve(cr);
    colour(cr, {0.55, 0.55, 0.55});
    cairo_set_line_width(cr, 0.6);
    cairo_stroke(cr);
    for (std::size_t li = 0; li < lab.lines.size(); ++li) {
      const double y = lab.box.y0 + pad_y + li * line_h + 0.78 * line_h;
      for (const Span& sp : lab.lines[li].spans) {
        font(cr, kLabelFont, sp.bold);
        colour(cr, sp.colour);
        text_at(cr, sp.text, lab.box.x0 + pad_x + sp.dx, y);
      }
    }
  }
  cairo_restore(cr);

  // Frame, ticks inward on all sides, numbers left and below.
  colour(cr, kBlack);
  cairo_set_line_width(cr, 0.9);
  cairo_rectangle(cr, L.plot.x0, L.plot.y0, L.plot.w(), L.plot.h());
  cairo_stroke(cr);
  cairo_set_line_width(cr, 0.7);
  const double tl = 5;
  font(cr, kTickFont);
  for (double v : L.xticks) {
    const double x = L.X(v);
    cairo_move_to(cr, x, L.plot.y1);
    cairo_line_to(cr, x, L.plot.y1 - tl);
    cairo_move_to(cr, x, L.plot.y0);
    cairo_line_to(cr, x, L.plot.y0 + tl);
    cairo_stroke(cr);
    text_at(cr, number(v, L.decimals), x, L.plot.y1 + 15, 0.5);
  }
  for (double v : L.yticks) {
    const double y = L.Y(v);
    cairo_move_to(cr, L.plot.x0, y);
    cairo_line_to(cr, L.plot.x0 + tl, y);
    cairo_move_to(cr, L.plot.x1, y);
    cairo_line_to(cr, L.plot.x1 - tl, y);
    cairo_stroke(cr);
    text_at(cr, number(v, L.decimals), L.plot.x0 - 6, y + 3.5, 1.0);
  }
  font(cr, kAxisFont);
  text_at(cr, "x [m]", 0.5 * (L.plot.x0 + L.plot.x1), L.plot.y1 + 36, 0.5);
  cairo_save(cr);
  cairo_translate(cr, L.plot.x0 - 46, 0.5 * (L.plot.y0 + L.plot.y1));
  cairo_rotate(cr, -std::numbers::pi / 2);
  text_at(cr, "y [m]", 0, 0, 0.5);
  cairo_restore(cr);

  // Legend and title.
  font(cr, kLegendFont);
  for (const LegendItem& it : L.legend) {
    const double x = it.x, y = it.y;
    switch (it.kind) {
      case LegendItem::Track:
        cairo_set_line_width(cr, 2.2);
        cairo_move_to(cr, x, y);
        cairo_line_to(cr, x + 22, y);
        colour(cr, palette(it.vehicle));
        cairo_stroke(cr);
        break;
      case LegendItem::Obstacle:
        cairo_rectangle(cr, x + 4, y - 5, 14, 10);
        colour(cr, kObstacleFill);
        cairo_fill_preserve(cr);
        colour(cr, kObstacleEdge);
        cairo_set_line_width(cr, 0.8);
        cairo_stroke(cr);
        break;
      case LegendItem::Note:
        break;
      case LegendItem::Area: {
        cairo_rectangle(cr, x + 2, y - 5, 18, 10);
        colour(cr, kAreaFill);
        cairo_fill_preserve(cr);
        colour(cr, kAreaEdge);
        cairo_set_line_width(cr, 1.0);
        const double d[] = {3.0, 2.0};
        cairo_set_dash(cr, d, 2, 0);
        cairo_stroke(cr);
        cairo_set_dash(cr, nullptr, 0, 0);
        break;
      }
    }
    colour(cr, kBlack);
    text_at(cr, it.text, it.kind == LegendItem::Note ? x : x + 27, y + 3.5);
  }
  if (!in.title.empty()) {
    font(cr, kTitleFont, true);
    colour(cr, kBlack);
    text_at(cr, in.title, 0.5 * kW, 22, 0.5);
  }
}

// --- output --------------------------------------------------------------

namespace fs = std::filesystem;

fs::path temp_beside(const std::string& path) {
  const fs::path target(path);
  return target.parent_path() / (".tmp." + target.filename().string() + ".shoal");
}

void remove_quietly(const fs::path& p) {
  std::error_code ec;
  fs::remove(p, ec);
}

Layout layout_for(const FigureInput& in) {
  SurfacePtr ms(cairo_image_surface_create(CAIRO_FORMAT_RGB24, 1, 1));
  CairoPtr m(cairo_create(ms.get()));
  setup_text(m.get());
  return make_layout(in, m.get());
}

// Renders the SVG to `tmp`; returns an error message or "" on success.
std::string write_svg(const FigureInput& in, const Layout& L, const fs::path& tmp) {
  SurfacePtr s(cairo_svg_surface_create(tmp.c_str(), L.W, L.H));
  if (cairo_surface_status(s.get()) != CAIRO_STATUS_SUCCESS)
    return cairo_status_to_string(cairo_surface_status(s.get()));
  cairo_svg_surface_restrict_to_version(s.get(), CAIRO_SVG_VERSION_1_1);
  {
    CairoPtr cr(cairo_create(s.get()));
    draw(cr.get(), L, in);
    if (cairo_status(cr.get()) != CAIRO_STATUS_SUCCESS) return cairo_status_to_string(cairo_status(cr.get()));
  }
  cairo_surface_finish(s.get());
  if (cairo_surface_status(s.get()) != CAIRO_STATUS_SUCCESS)
    return cairo_status_to_string(cairo_surface_status(s.get()));
  return "";
}

std::string write_png(const FigureInput& in, const Layout& L, int png_width, const fs::path& tmp) {
  const double k = png_width / L.W;
  const int h = int(std::lround(L.H * k));
  SurfacePtr s(cairo_image_surface_create(CAIRO_FORMAT_RGB24, png_width, h));
  if (cairo_surface_status(s.get()) != CAIRO_STATUS_SUCCESS)
    return cairo_status_to_string(cairo_surface_status(s.get()));
  {
    CairoPtr cr(cairo_create(s.get()));
    cairo_scale(cr.get(), k, k);
    draw(cr.get(), L, in);
    if (cairo_status(cr.get()) != CAIRO_STATUS_SUCCESS) return cairo_status_to_string(cairo_status(cr.get()));
  }
  cairo_surface_flush(s.get());
  const cairo_status_t st = cairo_surface_write_to_png(s.get(), tmp.c_str());
  if (st != CAIRO_STATUS_SUCCESS) return cairo_status_to_string(st);
  return "";
}

}  // namespace

std::array<double, 3> track_colour(std::size_t i) {
  const Rgb c = palette(i);
  return {c.r, c.g, c.b};
}
std::array<double, 3> obstacle_fill() { return {kObstacleFill.r, kObstacleFill.g, kObstacleFill.b}; }

FigureFrame figure_frame(const FigureInput& in, int png_width) {
  validate(in, png_width);
  const Layout L = layout_for(in);
  const double k = png_width / L.W;
  FigureFrame f;
  f.width = png_width;
  f.height = int(std::lround(L.H * k));
  f.scale = L.s * k;
  f.xmin = L.xmin;
  f.ymin = L.ymin;
  f.px0 = L.plot.x0 * k;
  f.py0 = L.plot.y1 * k;
  return f;
}

void render_figure(const FigureInput& in, const std::string& svg_path, const std::string& png_path,
                   int png_width) {
  validate(in, png_width);
  if (svg_path.empty() || png_path.empty()) throw InputError("", 0, "figure: empty output path");
  if (fs::path(svg_path).lexically_normal() == fs::path(png_path).lexically_normal())
    throw InputError(svg_path, 0, "figure: the SVG and PNG paths are the same");
  const Layout L = layout_for(in);

  const fs::path svg_tmp = temp_beside(svg_path), png_tmp = temp_beside(png_path);
  std::string err = write_svg(in, L, svg_tmp);
  if (!err.empty()) {
    remove_quietly(svg_tmp);
    throw InputError(svg_path, 0, "cannot write SVG figure: " + err);
  }
  err = write_png(in, L, png_width, png_tmp);
  if (!err.empty()) {
    remove_quietly(svg_tmp);
    remove_quietly(png_tmp);
    throw InputError(png_path, 0, "cannot write PNG figure: " + err);
  }
  std::error_code ec;
  fs::rename(svg_tmp, svg_path, ec);
  if (ec) {
    remove_quietly(svg_tmp);
    remove_quietly(png_tmp);
    throw InputError(svg_path, 0, "cannot move SVG figure into place: " + ec.message());
  }
  fs::rename(png_tmp, png_path, ec);
  if (ec) {
    remove_quietly(png_tmp);
    remove_quietly(svg_path);
    throw InputError(png_path, 0, "cannot move PNG figure into place: " + ec.message());
  }
}

}  // namespace shoal::report
