add_executable(shoal_scenario_tests ${CMAKE_CURRENT_LIST_DIR}/test_scenario.cpp)
target_link_libraries(shoal_scenario_tests PRIVATE shoal_scenario shoal_test_support GTest::gtest_main)
gtest_discover_tests(shoal_scenario_tests DISCOVERY_TIMEOUT 60)

# The scenario family (scenario/family.h, issue 15 point 7): the generator,
# and the mission on 24 of its seeds (needs the simulator).
add_executable(shoal_scenario_family_tests ${CMAKE_CURRENT_LIST_DIR}/test_family.cpp)
target_link_libraries(shoal_scenario_family_tests PRIVATE shoal_scenario shoal_sim shoal_report shoal_test_support fmt::fmt GTest::gtest_main)
gtest_discover_tests(shoal_scenario_family_tests DISCOVERY_TIMEOUT 60)
