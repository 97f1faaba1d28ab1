# The follower's supervisor (models/des/follower_*.yaml) and its consistency
# with the leader's on the shared events; its own executable so it builds and
# runs on its own.
add_executable(shoal_follower_spec_tests ${CMAKE_CURRENT_LIST_DIR}/test_follower_spec.cpp)
target_link_libraries(shoal_follower_spec_tests PRIVATE shoal_des shoal_test_support GTest::gtest_main)
include(GoogleTest)
gtest_discover_tests(shoal_follower_spec_tests DISCOVERY_TIMEOUT 60)

# The relay role's supervisor (models/des/relay_*.yaml over follower_plant.yaml)
# and its consistency with the downstream follower's H_f.
add_executable(shoal_relay_spec_tests ${CMAKE_CURRENT_LIST_DIR}/test_relay_spec.cpp)
target_link_libraries(shoal_relay_spec_tests PRIVATE shoal_des shoal_test_support GTest::gtest_main)
gtest_discover_tests(shoal_relay_spec_tests DISCOVERY_TIMEOUT 60)
