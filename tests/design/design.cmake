add_executable(shoal_design_tests ${CMAKE_CURRENT_SOURCE_DIR}/design/test_comparison.cpp
                                  ${CMAKE_CURRENT_SOURCE_DIR}/design/test_sway_model.cpp)
target_link_libraries(shoal_design_tests PRIVATE shoal_design shoal_test_support GTest::gtest_main)
gtest_discover_tests(shoal_design_tests DISCOVERY_TIMEOUT 60)
include(${CMAKE_CURRENT_LIST_DIR}/verify.cmake)
