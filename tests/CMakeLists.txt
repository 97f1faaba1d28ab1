include(GoogleTest)

# Reference data outside the repository (the paper's reconstructed models and
# the benchmark sets) lives in ../shared beside the checkout, as in CI.
set(SHOAL_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" CACHE PATH "shared/ reference folder")

add_library(shoal_test_support INTERFACE)
target_compile_definitions(shoal_test_support INTERFACE
  SHOAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  SHOAL_SHARED_DIR="${SHOAL_SHARED_DIR}")
target_include_directories(shoal_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})

add_executable(shoal_des_tests
  des/test_core.cpp
  des/test_synthesis.cpp
  des/test_golden.cpp
  des/test_properties.cpp
  des/test_conformance.cpp
)
target_link_libraries(shoal_des_tests PRIVATE shoal_des shoal_test_support GTest::gtest_main)
gtest_discover_tests(shoal_des_tests DISCOVERY_TIMEOUT 60)

add_executable(shoal_cli_tests cli/test_cli.cpp cli/test_vehicle_cli.cpp cli/test_design_cli.cpp cli/test_run_cli.cpp)
target_link_libraries(shoal_cli_tests PRIVATE shoal_test_support GTest::gtest_main nlohmann_json::nlohmann_json)
target_compile_definitions(shoal_cli_tests PRIVATE SHOAL_EXE="$<TARGET_FILE:shoal>")
add_dependencies(shoal_cli_tests shoal)
# Issue 13's command-line checks (every command but `shoal run`), and the
# value parsers themselves.
target_sources(shoal_cli_tests PRIVATE cli/test_cli_input.cpp cli/test_arguments.cpp)
target_link_libraries(shoal_cli_tests PRIVATE shoal_cli_args)
gtest_discover_tests(shoal_cli_tests DISCOVERY_TIMEOUT 60)

include(${CMAKE_CURRENT_SOURCE_DIR}/des/formats.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/des/families.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/vehicle/vehicle.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/guidance/guidance.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/control/control.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/mission/mission.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/des/follower_spec.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/report/report.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/scenario/scenario.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/design/design.cmake)
