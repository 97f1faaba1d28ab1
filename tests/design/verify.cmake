# Monte Carlo verification (design/verify.h), after control.cmake: the tests,
# and the allocation test with the counting allocator in a binary of its own.
add_executable(shoal_design_verify_tests ${CMAKE_CURRENT_LIST_DIR}/test_verify.cpp)
target_link_libraries(shoal_design_verify_tests PRIVATE shoal_design shoal_test_support GTest::gtest_main)
gtest_discover_tests(shoal_design_verify_tests DISCOVERY_TIMEOUT 60)

add_executable(shoal_design_alloc_tests ${CMAKE_CURRENT_LIST_DIR}/test_verify_alloc.cpp
  ${CMAKE_CURRENT_LIST_DIR}/../support/counting_new.cpp)
target_link_libraries(shoal_design_alloc_tests PRIVATE shoal_design shoal_test_support GTest::gtest_main)
gtest_discover_tests(shoal_design_alloc_tests DISCOVERY_TIMEOUT 60)
