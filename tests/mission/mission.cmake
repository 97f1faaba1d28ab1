add_executable(shoal_mission_tests ${CMAKE_CURRENT_LIST_DIR}/test_supervisor.cpp ${CMAKE_CURRENT_LIST_DIR}/test_link.cpp)
target_link_libraries(shoal_mission_tests PRIVATE shoal_mission shoal_test_support GTest::gtest_main)
gtest_discover_tests(shoal_mission_tests DISCOVERY_TIMEOUT 60)

add_executable(shoal_mission_run_tests ${CMAKE_CURRENT_LIST_DIR}/test_mission.cpp ${CMAKE_CURRENT_LIST_DIR}/test_failures.cpp ${CMAKE_CURRENT_LIST_DIR}/test_decisions.cpp)
target_link_libraries(shoal_mission_run_tests PRIVATE shoal_sim shoal_report shoal_test_support GTest::gtest_main)
gtest_discover_tests(shoal_mission_run_tests DISCOVERY_TIMEOUT 60)

# The mission loop's allocation test replaces global operator new/delete: a binary of its own.
add_executable(shoal_mission_alloc_tests ${CMAKE_CURRENT_LIST_DIR}/test_mission_alloc.cpp
  ${CMAKE_CURRENT_LIST_DIR}/../support/counting_new.cpp)
target_link_libraries(shoal_mission_alloc_tests PRIVATE shoal_sim shoal_test_support GTest::gtest_main)
gtest_discover_tests(shoal_mission_alloc_tests DISCOVERY_TIMEOUT 60)

# The relay role (mission/relay_role.h) against the former C++ rule; counts
# heap allocations (tests/support/counting_new.cpp replaces operator new).
add_executable(shoal_relay_role_tests ${CMAKE_CURRENT_LIST_DIR}/test_relay_role.cpp
  ${CMAKE_CURRENT_LIST_DIR}/../support/counting_new.cpp)
target_link_libraries(shoal_relay_role_tests PRIVATE shoal_mission shoal_test_support GTest::gtest_main)
gtest_discover_tests(shoal_relay_role_tests DISCOVERY_TIMEOUT 60)
