// The mission loop makes no heap allocation after set-up while nothing
// happens: every period of a straight lane (sensing, the link's status and
// acknowledgements owed, decisions, laws, integration, recording) runs on
// storage sized at start-up. Events and messages are logged, which
// allocates; the window asserted here has none. Global operator new/delete
// are replaced for this binary (tests/support/counting_new.cpp).
#include <cstdio>
#include <string>

#include <gtest/gtest.h>

#include "scenario/scenario_io.h"
#include "sim/mission.h"
#include "sim/mission_setup.h"
#include "support/counting_new.h"

namespace shoal::sim {
namespace {

TEST(MissionNoAllocation, AStraightLaneRunsWithoutAllocating) {
  scenario::Scenario s = scenario::default_scenario();
  // A rock the sonar is tested against every period but never sees in the
  // window (180 m off the first lane).
  s.obstacles = {guidance::Circle{guidance::Vec2(300, 200), 5}};
  s.duration = 300;
  MissionSetup setup = mission_setup(s);
  // The progress callback runs every 500 periods (100 s): the window is
  // [100 s, 200 s), on the first lane, after the formation was made.
  long at[3] = {-1, -1, -1};
  int calls = 0;
  setup.progress = [&](double) {
    if (calls < 3) at[calls] = test::allocation_count();
    ++calls;
  };
  const MissionResult r = run_mission(setup);
  ASSERT_GE(calls, 3);
  int in_window = 0;
  for (const auto& e : r.events) in_window += e.t >= 100.0 && e.t < 200.0;
  ASSERT_EQ(in_window, 0) << "the window is meant to be event-free";
  const long during = at[2] - at[1];
  std::printf("  %ld allocations over 500 periods of a 3-AUV mission (%zu events before and after)\n", during,
              r.events.size());
  EXPECT_EQ(during, 0);
  // The counter sees the executive's allocations: the first 100 s, with the
  // formation made and its messages logged, do allocate.
  EXPECT_GT(at[1] - at[0], 0);
  EXPECT_GT(r.samples.size(), 0u);
}

}  // namespace
}  // namespace shoal::sim
