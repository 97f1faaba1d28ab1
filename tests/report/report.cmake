# The report module (src/report): coverage measure and the mission figure.
# The figure test reads its PNG back with cairo, so it links cairo itself.
add_executable(shoal_report_tests ${CMAKE_CURRENT_LIST_DIR}/test_report.cpp ${CMAKE_CURRENT_LIST_DIR}/test_result_folder.cpp)
target_link_libraries(shoal_report_tests PRIVATE shoal_report shoal_test_support PkgConfig::CAIRO GTest::gtest_main)
gtest_discover_tests(shoal_report_tests DISCOVERY_TIMEOUT 60)
