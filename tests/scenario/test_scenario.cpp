// Scenario files: the shipped ones load and mean what they say; write -> parse
// is exact; the built-in default works from any folder; every kind of bad
// input is one InputError naming the file, the line and the key path.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "common/input_error.h"
#include "guidance/detour.h"
#include "guidance/lawnmower.h"
#include "scenario/scenario_io.h"

namespace shoal::scenario {
namespace {

namespace fs = std::filesystem;

const std::string kRoot = SHOAL_SOURCE_DIR;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Distance and bearing of a follower from its leader, eq. (5) of the paper
// with the arctan reduced to (-pi/2, pi/2] (docs/control.md).
void slot_of(const vehicle::State& l, const vehicle::State& f, double* s, double* theta) {
  *s = std::hypot(f.x - l.x, f.y - l.y);
  double t = std::atan((f.y - l.y) / (f.x - l.x)) - f.psi;
  while (t > M_PI / 2) t -= M_PI;
  while (t <= -M_PI / 2) t += M_PI;
  *theta = t;
}

TEST(Scenario, ShippedDefaultIsThePapersSecIV) {
  const Scenario s = load_scenario(kRoot + "/scenarios/paper_sec4.yaml");
  EXPECT_EQ(s.name, "paper_sec4");
  EXPECT_EQ(s.seed, 1u);
  EXPECT_EQ(s.duration, 3000);
  EXPECT_EQ(s.control_period, 0.2);
  EXPECT_EQ(s.integrator_substep, 0.02);
  EXPECT_EQ(s.gains.h, s.control_period);
  ASSERT_EQ(s.fleet.size(), 3u);
  EXPECT_EQ(s.fleet[0].name, "AUV0");
  EXPECT_EQ(s.fleet[0].role, Role::Leader);
  EXPECT_EQ(s.fleet[0].leader_index, -1);
  EXPECT_EQ(s.fleet[1].leader, "AUV0");
  EXPECT_EQ(s.fleet[1].leader_index, 0);
  EXPECT_EQ(s.fleet[2].leader, "AUV1");
  EXPECT_EQ(s.fleet[2].leader_index, 1);
  for (const auto& v : s.fleet) {
    EXPECT_EQ(v.vehicle_file, "models/vehicles/paper_auv.yaml");
    EXPECT_EQ(v.params.m, 2200);
    EXPECT_EQ(v.params.Iz, 2000);
  }
  EXPECT_EQ(s.slot.distance, 11.66);
  EXPECT_EQ(s.slot.bearing, 1.03);
  // Every follower starts in its left slot: s* = 11.66 m, theta* = -1.03 rad.
  for (std::size_t i = 1; i < 3; ++i) {
    double d = 0, th = 0;
    slot_of(s.fleet[s.fleet[i].leader_index].start, s.fleet[i].start, &d, &th);
    EXPECT_NEAR(d, s.slot.distance, 0.01) << s.fleet[i].name;
    EXPECT_NEAR(th, -s.slot.bearing, 0.001) << s.fleet[i].name;
  }
  EXPECT_EQ(s.supervisors.leader_plant.model.num_states(), 7u);
  EXPECT_EQ(s.supervisors.leader_spec.model.num_states(), 14u);
  EXPECT_GT(s.supervisors.follower_plant.model.num_states(), 0u);
  EXPECT_GT(s.supervisors.follower_spec.model.num_states(), 0u);
  EXPECT_EQ(s.sensors.sonar.range, 60);
  EXPECT_DOUBLE_EQ(s.sensors.sonar.half_fov, M_PI / 3);
  EXPECT_EQ(s.link.range, 500);
  EXPECT_EQ(s.link.delay, 0.5);
  EXPECT_EQ(s.link.loss_rate, 0);
  EXPECT_TRUE(s.link_outages.empty());
  EXPECT_EQ(s.current.kind, vehicle::Current::Kind::None);
}

TEST(Scenario, DefaultGeometryFitsTheLawnmower) {
  const Scenario s = load_scenario(kRoot + "/scenarios/paper_sec4.yaml");
  guidance::LawnmowerSpec spec;
  spec.polygon = s.area.polygon;
  spec.heading = s.area.lane_heading;
  spec.spacing = s.area.lane_spacing;
  spec.first_turn = s.area.first_turn;
  const guidance::Lawnmower lm = guidance::plan_lawnmower(spec);
  ASSERT_EQ(lm.lanes.size(), 6u);
  // The leader starts at the first lane's start.
  const auto& lane = lm.lanes.front();
  EXPECT_NEAR(lane.start.x(), s.fleet[0].start.x, 1e-9);
  EXPECT_NEAR(lane.start.y(), s.fleet[0].start.y, 1e-9);
  EXPECT_NEAR(s.fleet[0].start.psi, s.area.lane_heading, 1e-12);
  // The left formation's followers lie inside the area's lateral extent,
  // towards the lanes still to come (first_turn = left).
  for (const auto& v : s.fleet) {
    EXPECT_GE(v.start.y - s.sensors.swath_width / 2, 0.0) << v.name;
    EXPECT_LE(v.start.y + s.sensors.swath_width / 2, 240.0) << v.name;
    EXPECT_GE(v.start.y, lane.start.y()) << v.name;
  }
  // The obstacle lies on the first lane, ahead; every vehicle's track passes
  // within the detection margin of it, and the leader's right-hand pass is the
  // shorter one.
  ASSERT_EQ(s.obstacles.size(), 1u);
  const auto& rock = std::get<guidance::Circle>(s.obstacles[0]);
  EXPECT_GT(rock.center.x(), 100);
  for (const auto& v : s.fleet) {
    EXPECT_LT(std::abs(rock.center.y() - v.start.y), rock.radius + s.sensors.sonar.detection_margin) << v.name;
  }
  const double right = s.fleet[0].start.y - (rock.center.y() - rock.radius);
  const double left = rock.center.y() + rock.radius - s.fleet[0].start.y;
  EXPECT_LT(right, left);
  EXPECT_LT(left + s.detour_clearance, s.area.lane_spacing);  // either pass fits within a lane spacing
  // The leader's detour on the right exists within one lane spacing ...
  guidance::DetourSpec ds;
  ds.obstacle = s.obstacles[0];
  ds.side = guidance::Side::Right;
  ds.clearance = s.detour_clearance;
  ds.max_offset = s.area.lane_spacing;
  const guidance::Detour d = guidance::plan_detour(lm.path, lane.s_start + 20, ds);
  EXPECT_NEAR(d.offset, right + s.detour_clearance, 1.0);
  EXPECT_GE(d.min_clearance, s.detour_clearance - 0.05);
  // ... and in blocked_lane.yaml none does, on either side.
  const Scenario b = load_scenario(kRoot + "/scenarios/blocked_lane.yaml");
  for (auto side : {guidance::Side::Left, guidance::Side::Right}) {
    ds.obstacle = b.obstacles[0];
    ds.side = side;
    try {
      guidance::plan_detour(lm.path, lane.s_start + 20, ds);
      ADD_FAILURE() << "a detour around the wall exists";
    } catch (const guidance::PlanningError& e) {
      EXPECT_EQ(e.kind(), guidance::PlanningError::Kind::Infeasible) << e.what();
    }
  }
}

TEST(Scenario, FaultScenariosLoad) {
  const Scenario base = load_scenario(kRoot + "/scenarios/paper_sec4.yaml");
  const Scenario outage = load_scenario(kRoot + "/scenarios/link_outage.yaml");
  ASSERT_EQ(outage.link_outages.size(), 1u);
  EXPECT_EQ(outage.link_outages[0].vehicle, "AUV2");
  EXPECT_EQ(outage.link_outages[0].from, 300);
  EXPECT_EQ(outage.link_outages[0].to, 360);
  auto d = differences(base, outage);
  EXPECT_EQ(d, (std::vector<std::string>{"name", "link_outages"}));

  const Scenario blocked = load_scenario(kRoot + "/scenarios/blocked_lane.yaml");
  d = differences(base, blocked);
  EXPECT_EQ(d, (std::vector<std::string>{"name", "obstacles[0]"}));
  ASSERT_EQ(blocked.obstacles.size(), 1u);
  const auto& wall = std::get<guidance::ConvexPolygon>(blocked.obstacles[0]);
  // It spans the area's whole width and more than a lane spacing beyond both
  // borders: no detour within the lane spacing exists.
  double ymin = 1e9, ymax = -1e9;
  for (const auto& p : wall.vertices) {
    ymin = std::min(ymin, p.y());
    ymax = std::max(ymax, p.y());
  }
  const double y0 = blocked.fleet[0].start.y;
  EXPECT_LT(ymin, 0);
  EXPECT_GT(ymax, 240);
  EXPECT_GT(y0 - ymin + blocked.detour_clearance, 2 * blocked.area.lane_spacing);  // pass on the right
  EXPECT_GT(ymax - y0 + blocked.detour_clearance, 2 * blocked.area.lane_spacing);  // pass on the left
}

// A scenario using every feature the schema has.
const char* kRich = R"(name: "rich: every feature, quoted"
seed: 18446744073709551615
duration: 1234.5
control_period: 0.2
integrator_substep: 0.015
area:
  polygon: [[0, 0], [300.25, -10], [320, 200], [-5, 190]]
  lane_heading_deg: 33.3
  first_turn: right
  lane_spacing: 37.5
obstacles:
  - {kind: circle, center: [100.1, 50.2], radius: 0.3}
  - kind: polygon
    vertices: [[10, 10], [20, 10], [15, 18]]
current:
  kind: linear
  velocity: [0.1, -0.05]
  origin: [12, 13]
  gradient: [[0, 0.001], [-0.0002, 0]]
formation: {slot_distance: 12.5, slot_bearing: 0.7}
fleet:
  - name: lead-1
    vehicle: models/vehicles/paper_auv.yaml
    start: [1e-3, -2.5, -170.25, 0]
    role: leader
  - name: f_2
    vehicle: models/vehicles/paper_auv.yaml
    start: [3, 4, 359.9, 2]
    role: follower
    leader: f_3
  - name: f_3
    vehicle: models/vehicles/paper_auv.yaml
    start: [7, 8, 7, 1]
    role: follower
    leader: lead-1
gains: models/gains/hand_tuned.yaml
sensors:
  sonar: {range: 45.5, half_fov_deg: 37.7, range_noise: 0, detection_margin: 2.25}
  navigation_noise_scale: 0.3
  swath_width: 12.1
link: {range: 123, delay: 0, loss_rate: 0.125}
link_outages:
  - {vehicle: f_2, from: 0, to: 1e-3}
  - {vehicle: lead-1, from: 10.5, to: 20}
supervisors:
  leader_plant: models/des/leader_plant_minimal.yaml
  leader_spec: models/des/leader_spec_minimal.yaml
  follower_plant: models/des/follower_plant.yaml
  follower_spec: models/des/follower_spec.yaml
detour_clearance: 4.5
wait_timeout: 33.25
)";

void expect_round_trip(const Scenario& s) {
  const std::string text = write_scenario(s);
  const Scenario back = parse_scenario(text, "echo/scenario.yaml", ResourceResolver::standard());
  EXPECT_EQ(differences(s, back), std::vector<std::string>{}) << text;
  // Writing is deterministic: the echo of the echo is the echo (but for the source line).
  const auto body = [](const std::string& t) {
    const auto at = t.find("# Read from");
    return at == std::string::npos ? t : t.substr(0, at) + t.substr(t.find('\n', at) + 1);
  };
  EXPECT_EQ(body(write_scenario(back)), body(text));
}

TEST(Scenario, WriteThenParseIsExact) {
  for (const char* f : {"paper_sec4.yaml", "link_outage.yaml", "blocked_lane.yaml"}) {
    SCOPED_TRACE(f);
    expect_round_trip(load_scenario(kRoot + "/scenarios/" + f));
  }
  const Scenario rich = parse_scenario(kRich, "mem/rich.yaml", ResourceResolver::standard());
  EXPECT_EQ(rich.name, "rich: every feature, quoted");
  EXPECT_EQ(rich.seed, 18446744073709551615ull);
  EXPECT_EQ(rich.fleet[1].leader_index, 2);
  EXPECT_EQ(rich.current.kind, vehicle::Current::Kind::Linear);
  expect_round_trip(rich);

  // The other current kinds, and no obstacles / outages.
  std::string t = kRich;
  const auto cut = [&](const std::string& from, const std::string& to, const std::string& with) {
    const auto i = t.find(from), j = t.find(to);
    ASSERT_NE(i, std::string::npos);
    ASSERT_NE(j, std::string::npos);
    t = t.substr(0, i) + with + t.substr(j);
  };
  cut("current:", "formation:",
      "current:\n  kind: grid\n  origin: [-1, 2]\n  spacing: [10, 20.5]\n"
      "  vx: [[0, 0.1, 0.2], [0.3, 0.4, 0.5]]\n  vy: [[1, 2, 3], [4, 5, 6.25]]\n");
  cut("obstacles:", "current:", "obstacles: []\n");
  cut("link_outages:", "supervisors:", "");
  const Scenario grid = parse_scenario(t, "mem/grid.yaml", ResourceResolver::standard());
  EXPECT_EQ(grid.current.grid.nx, 3);
  EXPECT_EQ(grid.current.grid.ny, 2);
  EXPECT_TRUE(grid.obstacles.empty());
  EXPECT_TRUE(grid.link_outages.empty());
  expect_round_trip(grid);
  cut("current:", "formation:", "current: {kind: uniform, velocity: [-0.2, 0.35]}\n");
  expect_round_trip(parse_scenario(t, "mem/uniform.yaml", ResourceResolver::standard()));

  // Referenced files are echoed as given.
  const std::string echo = write_scenario(load_scenario(kRoot + "/scenarios/paper_sec4.yaml"));
  EXPECT_NE(echo.find("vehicle: models/vehicles/paper_auv.yaml"), std::string::npos);
  EXPECT_NE(echo.find("gains: models/gains/mission.yaml"), std::string::npos);
  EXPECT_NE(echo.find("follower_spec: models/des/follower_spec.yaml"), std::string::npos);
  EXPECT_NE(echo.find("lane_heading_deg: 0\n"), std::string::npos);
  EXPECT_NE(echo.find("half_fov_deg: 60,"), std::string::npos);
}

TEST(Scenario, MakeCurrentBuildsTheField) {
  const Scenario rich = parse_scenario(kRich, "mem/rich.yaml", ResourceResolver::standard());
  const vehicle::Current c = make_current(rich.current);
  const auto v = c.at(12 + 100, 13 + 10);  // V0 + J (p - p0)
  EXPECT_NEAR(v.vx, 0.1 + 0.001 * 10, 1e-12);
  EXPECT_NEAR(v.vy, -0.05 - 0.0002 * 100, 1e-12);
}

// Runs `f` with the working folder set to `dir`.
template <class F>
void in_folder(const fs::path& dir, F&& f) {
  const fs::path old = fs::current_path();
  fs::current_path(dir);
  try {
    f();
  } catch (...) {
    fs::current_path(old);
    throw;
  }
  fs::current_path(old);
}

TEST(Scenario, BuiltInCopiesMatchTheFiles) {
  const auto files = builtin_files();
  EXPECT_GE(files.size(), 9u);
  for (const auto& f : files) {
    const auto t = builtin_file(f);
    ASSERT_TRUE(t) << f;
    EXPECT_EQ(std::string(*t), slurp(kRoot + "/" + f)) << f << " (rebuild: the copy is regenerated when the file changes)";
  }
  EXPECT_FALSE(builtin_file("models/nope.yaml"));
}

TEST(Scenario, DefaultLoadsFromAnyFolderWithoutTheSourceTree) {
  const Scenario from_tree = load_scenario(kRoot + "/scenarios/paper_sec4.yaml");
  const fs::path tmp = fs::temp_directory_path() / ("shoal_scenario_test_" + std::to_string(getpid()));
  fs::create_directories(tmp);
  in_folder(tmp, [&] {
    const Scenario d = default_scenario();
    EXPECT_EQ(d.source, "built-in:scenarios/paper_sec4.yaml");
    EXPECT_EQ(differences(d, from_tree), std::vector<std::string>{});
    EXPECT_EQ(d.gains.source, "built-in:models/gains/mission.yaml");
    EXPECT_EQ(d.fleet[0].params.source, "built-in:models/vehicles/paper_auv.yaml");
    EXPECT_EQ(d.supervisors.follower_spec.model.source(), "built-in:models/des/follower_spec.yaml");

    // A copy of a shipped scenario elsewhere, with no project root to fall
    // back on: the references resolve to the built-in copies.
    for (const char* f : {"paper_sec4.yaml", "link_outage.yaml", "blocked_lane.yaml"}) {
      const fs::path copy = tmp / f;
      std::ofstream(copy) << slurp(kRoot + "/scenarios/" + f);
      const Scenario s = load_scenario(f, ResourceResolver({}, true));
      EXPECT_EQ(s.gains.source, "built-in:models/gains/mission.yaml") << f;
      EXPECT_EQ(differences(s, load_scenario(kRoot + "/scenarios/" + f)), std::vector<std::string>{}) << f;
    }
    // Without built-in copies and roots nothing is found: the message says where it looked.
    try {
      load_scenario("paper_sec4.yaml", ResourceResolver({}, false));
      ADD_FAILURE() << "expected InputError";
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), "paper_sec4.yaml");
      EXPECT_NE(std::string(e.what()).find("fleet[0].vehicle: cannot find 'models/vehicles/paper_auv.yaml'"),
                std::string::npos)
          << e.what();
    }
  });
  fs::remove_all(tmp);
}

TEST(Scenario, ReferencesResolveFromTheScenarioFolderFirst) {
  const fs::path tmp = fs::temp_directory_path() / ("shoal_scenario_local_" + std::to_string(getpid()));
  fs::create_directories(tmp / "models/gains");
  // A local gains file with another nominal speed shadows the project's.
  std::string g = slurp(kRoot + "/models/gains/mission.yaml");
  const auto at = g.find("nominal_speed: 1.5");
  ASSERT_NE(at, std::string::npos);
  g.replace(at, 18, "nominal_speed: 1.25");
  std::ofstream(tmp / "models/gains/mission.yaml") << g;
  std::ofstream(tmp / "s.yaml") << slurp(kRoot + "/scenarios/paper_sec4.yaml");
  const Scenario s = load_scenario((tmp / "s.yaml").string());
  EXPECT_EQ(s.gains.nominal_speed, 1.25);
  EXPECT_EQ(s.gains.source, (tmp / "models/gains/mission.yaml").string());
  EXPECT_EQ(s.fleet[0].params.source, kRoot + "/models/vehicles/paper_auv.yaml");  // from the project root
  // Relative references that climb out of the scenario's folder work too.
  std::string t = slurp(kRoot + "/scenarios/paper_sec4.yaml");
  for (std::size_t i; (i = t.find(" models/")) != std::string::npos;) t.replace(i, 8, " ../models/");
  const Scenario up = parse_scenario(t, kRoot + "/scenarios/up.yaml", ResourceResolver::standard());
  EXPECT_EQ(up.fleet[0].vehicle_file, "../models/vehicles/paper_auv.yaml");
  const Scenario up_builtin = parse_scenario(t, "scenarios/up.yaml", ResourceResolver::builtin_only());
  EXPECT_EQ(up_builtin.gains.source, "built-in:models/gains/mission.yaml");
  fs::remove_all(tmp);
}

// --- bad input ---------------------------------------------------------------------

const char* kBase = R"(name: test
seed: 1
duration: 3000
control_period: 0.2
integrator_substep: 0.02
area:
  polygon: [[0, 0], [400, 0], [400, 240], [0, 240]]
  lane_heading_deg: 0
  first_turn: left
  lane_spacing: 40
obstacles:
  - {kind: circle, center: [150, 28], radius: 10}
current: {kind: none}
formation: {slot_distance: 11.66, slot_bearing: 1.03}
fleet:
  - name: AUV0
    vehicle: models/vehicles/paper_auv.yaml
    start: [0, 20, 0, 1.5]
    role: leader
  - name: AUV1
    vehicle: models/vehicles/paper_auv.yaml
    start: [-6, 30, 0, 1.5]
    role: follower
    leader: AUV0
  - name: AUV2
    vehicle: models/vehicles/paper_auv.yaml
    start: [-12, 40, 0, 1.5]
    role: follower
    leader: AUV1
gains: models/gains/hand_tuned.yaml
sensors:
  sonar: {range: 60, half_fov_deg: 60, range_noise: 0.5, detection_margin: 5}
  navigation_noise_scale: 1
  swath_width: 20
link: {range: 500, delay: 0.5, loss_rate: 0}
link_outages:
  - {vehicle: AUV2, from: 300, to: 360}
supervisors:
  leader_plant: models/des/leader_plant.yaml
  leader_spec: models/des/leader_spec.yaml
  follower_plant: models/des/follower_plant.yaml
  follower_spec: models/des/follower_spec.yaml
detour_clearance: 5
wait_timeout: 120
)";

TEST(Scenario, BaseOfTheBadInputCasesIsGood) {
  const Scenario s = parse_scenario(kBase, "bad.yaml", ResourceResolver::standard());
  EXPECT_LT(s.fleet[2].start.x, 0);  // a start outside the area is allowed
}

struct Bad {
  const char* what;     // test name
  std::string from, to;  // replace the first `from` in kBase by `to` (from empty: append `to`)
  std::string marker;    // the error's line is the first line of the result containing this
  std::string expect;    // the message after "bad.yaml:LINE: "
};

std::string fmt_prefix(int line) { return "bad.yaml:" + std::to_string(line); }

int line_containing(const std::string& text, const std::string& marker) {
  const auto at = text.find(marker);
  if (at == std::string::npos) return -1;
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(at), '\n'));
}

TEST(Scenario, BadInputNamesFileLineAndKeyPath) {
  const std::vector<Bad> cases = {
      {"unknown top-level key", "", "colour: red\n", "colour", "colour: unknown key"},
      {"unknown nested key", "    role: leader\n", "    role: leader\n    colour: red\n", "colour",
       "fleet[0].colour: unknown key"},
      {"unknown key in a flow mapping", "detection_margin: 5}", "detection_margin: 5, beam: 2}", "beam",
       "sensors.sonar.beam: unknown key"},
      {"unknown key in an obstacle", "radius: 10}", "radius: 10, height: 3}", "height",
       "obstacles[0].height: unknown key"},
      {"repeated key", "seed: 1\n", "seed: 1\nseed: 2\n", "seed: 2", "seed: repeated key (first on line 2)"},
      {"missing top-level field", "duration: 3000\n", "", "name: test", "duration: missing"},
      {"missing nested field", "    start: [-6, 30, 0, 1.5]\n", "", "- name: AUV1", "fleet[1].start: missing"},
      {"missing follower's leader", "    leader: AUV1\n", "", "- name: AUV2", "fleet[2].leader: missing"},
      {"missing area key", "  first_turn: left\n", "", "  polygon:", "area.first_turn: missing"},
      {"wrong type: number", "seed: 1", "seed: one", "seed", "seed: expected a whole number"},
      {"wrong type: list length", "start: [0, 20, 0, 1.5]", "start: [0, 20, 0]", "start: [0, 20, 0]",
       "fleet[0].start: expected [x, y, heading_deg, speed]"},
      {"wrong type: element", "start: [-12, 40, 0, 1.5]", "start: [-12, forty, 0, 1.5]", "forty",
       "fleet[2].start[1]: expected a number, got 'forty'"},
      {"wrong type: mapping", "formation: {slot_distance: 11.66, slot_bearing: 1.03}", "formation: 11.66",
       "formation:", "formation: expected a mapping"},
      {"wrong type: list", "obstacles:\n  - {kind: circle, center: [150, 28], radius: 10}\n", "obstacles: 3\n",
       "obstacles:", "obstacles: expected a list"},
      {"wrong word", "first_turn: left", "first_turn: up", "first_turn", "area.first_turn: expected left | right"},
      {"hex is not a number", "lane_spacing: 40", "lane_spacing: 0x28", "lane_spacing",
       "area.lane_spacing: expected a number, got '0x28'"},
      {"duration <= 0", "duration: 3000", "duration: 0", "duration", "duration: must be in (0, 86400] s, got 0"},
      {"h <= 0", "control_period: 0.2", "control_period: -0.2", "control_period", "control_period: must be in (0, 10] s"},
      {"substep > h", "integrator_substep: 0.02", "integrator_substep: 0.5", "integrator_substep",
       "integrator_substep: 0.5 s is longer than control_period"},
      {"h differs from the gains'", "control_period: 0.2", "control_period: 0.1", "control_period",
       "control_period: 0.1 s differs from h = 0.2 s"},
      {"negative radius", "radius: 10}", "radius: -1}", "radius", "obstacles[0].radius: must be in (0, 10000] m, got -1"},
      {"loss rate above 1", "loss_rate: 0}", "loss_rate: 1.5}", "loss_rate", "link.loss_rate: must be a probability"},
      {"negative loss rate", "loss_rate: 0}", "loss_rate: -0.1}", "loss_rate", "link.loss_rate: must be a probability"},
      {"non-convex area", "[[0, 0], [400, 0], [400, 240], [0, 240]]",
       "[[0, 0], [400, 0], [200, 100], [400, 240], [0, 240]]", "polygon", "area.polygon: not convex at vertex 2"},
      {"non-convex obstacle", "  - {kind: circle, center: [150, 28], radius: 10}\n",
       "  - kind: polygon\n    vertices: [[0, 0], [10, 0], [5, 2], [10, 10], [0, 10]]\n", "vertices",
       "obstacles[0].vertices: not convex"},
      {"unknown obstacle kind", "kind: circle", "kind: square", "square", "obstacles[0].kind: expected circle | polygon"},
      {"bearing out of range", "slot_bearing: 1.03", "slot_bearing: 2", "slot_bearing",
       "formation.slot_bearing: must be in (0, pi/2)"},
      {"field of view out of range", "half_fov_deg: 60", "half_fov_deg: 270", "half_fov_deg",
       "sensors.sonar.half_fov_deg: must be in (0, 180]"},
      {"negative noise", "range_noise: 0.5", "range_noise: -0.5", "range_noise",
       "sensors.sonar.range_noise: must be in [0, 1000] m"},
      {"outage ends before it starts", "to: 360}", "to: 200}", "to: 200", "link_outages[0].to: must be later"},
      {"outage of an unknown vehicle", "vehicle: AUV2, from", "vehicle: AUV7, from", "AUV7",
       "link_outages[0].vehicle: unknown vehicle 'AUV7'"},
      {"unknown leader", "    leader: AUV1\n", "    leader: AUV9\n", "AUV9", "fleet[2].leader: unknown vehicle 'AUV9'"},
      {"duplicate name", "- name: AUV2", "- name: AUV1", "- name: AUV1\n    vehicle: models/vehicles/paper_auv.yaml\n    start: [-12",
       "fleet[2].name: duplicate vehicle name 'AUV1' (also fleet[1])"},
      {"cycle", "    leader: AUV0\n", "    leader: AUV2\n", "leader: AUV2",
       "fleet[1].leader: cycle AUV1 -> AUV2 -> AUV1"},
      {"self-follower", "    leader: AUV1\n", "    leader: AUV2\n", "leader: AUV2", "fleet[2].leader: cycle AUV2 -> AUV2"},
      {"no leader", "    role: leader\n", "    role: follower\n    leader: AUV2\n", "- name: AUV0",
       "fleet: no vehicle has 'role: leader'"},
      {"two leaders", "    role: follower\n    leader: AUV1\n", "    role: leader\n", "role: leader\ngains",
       "fleet[2].role: a second leader"},
      {"leader with a leader", "    role: leader\n", "    role: leader\n    leader: AUV1\n", "leader: AUV1\n  - name: AUV1",
       "fleet[0].leader: the leader follows no one"},
      {"missing vehicle file", "vehicle: models/vehicles/paper_auv.yaml\n    start: [0",
       "vehicle: models/vehicles/nope.yaml\n    start: [0", "nope", "fleet[0].vehicle: cannot find 'models/vehicles/nope.yaml'"},
      {"bad model extension", "follower_spec: models/des/follower_spec.yaml", "follower_spec: models/des/follower_spec.txt",
       "follower_spec", "supervisors.follower_spec: 'models/des/follower_spec.txt': unknown model file extension"},
      {"bad current", "current: {kind: none}", "current: {kind: uniform}", "current", "current: missing key 'velocity'"},
      {"wait_timeout <= 0", "wait_timeout: 120", "wait_timeout: 0", "wait_timeout", "wait_timeout: must be in (0, 86400] s"},
      {"YAML syntax", "seed: 1\n", "seed: [1\n", "seed: [1", "YAML syntax error"},
  };
  for (const Bad& b : cases) {
    SCOPED_TRACE(b.what);
    std::string text = kBase;
    if (b.from.empty()) {
      text += b.to;
    } else {
      const auto at = text.find(b.from);
      ASSERT_NE(at, std::string::npos);
      text.replace(at, b.from.size(), b.to);
    }
    const int line = line_containing(text, b.marker);
    ASSERT_GT(line, 0) << b.marker;
    try {
      parse_scenario(text, "bad.yaml", ResourceResolver::standard());
      ADD_FAILURE() << "no InputError";
    } catch (const InputError& e) {
      const std::string what = e.what();
      std::printf("  %-32s %s\n", b.what, what.c_str());
      EXPECT_EQ(e.file(), "bad.yaml") << what;
      if (std::string(b.what) != "YAML syntax") {
        EXPECT_EQ(e.line(), line) << what;
      }
      const std::string prefix = std::string(b.what) == "YAML syntax" ? "" : fmt_prefix(line) + ": ";
      EXPECT_NE(what.find(prefix + b.expect), std::string::npos) << what << "\n  expected: " << prefix << b.expect;
    }
  }
}

TEST(Scenario, ProblemInAReferencedFileNamesThatFileAndTheKey) {
  const fs::path tmp = fs::temp_directory_path() / ("shoal_scenario_badref_" + std::to_string(getpid()));
  fs::create_directories(tmp);
  std::string g = slurp(kRoot + "/models/gains/mission.yaml");
  const auto at = g.find("  k6: ");
  ASSERT_NE(at, std::string::npos);
  g.replace(at, g.find('\n', at) - at, "  k6: fast");
  const fs::path gains = tmp / "gains.yaml";
  std::ofstream(gains) << g;
  std::string text = kBase;
  text.replace(text.find("gains: models/gains/hand_tuned.yaml"), 35, "gains: " + gains.string());
  try {
    parse_scenario(text, "bad.yaml", ResourceResolver::standard());
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), gains.string());
    EXPECT_EQ(e.line(), line_containing(g, "k6: fast"));
    const std::string what = e.what();
    EXPECT_NE(what.find("k6"), std::string::npos) << what;
    EXPECT_NE(what.find(fmt_prefix(line_containing(text, "gains: /")) + " gains)"), std::string::npos) << what;
  }
  fs::remove_all(tmp);
}

TEST(Scenario, MissingFileIsAnInputError) {
  try {
    load_scenario("/nonexistent/s.yaml");
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "/nonexistent/s.yaml");
  }
}

}  // namespace
}  // namespace shoal::scenario
