# Modules, one library each; dependencies point one way (see docs/architecture.md).

# The ground floor every module may use: the one input-error type, the strict
# YAML key reader, angle helpers, the seeded random generator.
add_library(shoal_common common/input_error.cpp common/key_reader.cpp)
target_include_directories(shoal_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(shoal_common PUBLIC fmt::fmt yaml-cpp)

add_library(shoal_des
  des/automaton.cpp
  des/builder.cpp
  des/product.cpp
  des/graph_search.cpp
  des/operations.cpp
  des/synthesis.cpp
  des/checks.cpp
  des/language.cpp
  des/minimize.cpp
  des/phi.cpp
  des/format_yaml.cpp
  des/format_gen.cpp
  des/format_fsm.cpp
  des/format_supremica.cpp
  des/format_dot.cpp
  des/model_io.cpp
  des/families.cpp
)
target_include_directories(shoal_des PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(shoal_des PUBLIC shoal_common fmt::fmt PRIVATE yaml-cpp pugixml::pugixml)

add_library(shoal_vehicle
  vehicle/vehicle.cpp
  vehicle/integrator.cpp
  vehicle/current.cpp
  vehicle/params_io.cpp
)
target_include_directories(shoal_vehicle PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# yaml-cpp is public because params_io.h takes a YAML::Node (scenario files
# embed a current description).
target_link_libraries(shoal_vehicle PUBLIC Eigen3::Eigen yaml-cpp shoal_common PRIVATE fmt::fmt)

add_library(shoal_guidance
  guidance/path.cpp
  guidance/geometry.cpp
  guidance/lawnmower.cpp
  guidance/detour.cpp
)
target_include_directories(shoal_guidance PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# Boost is header-only here (Math: quadrature, root finding, Brent minima).
target_link_libraries(shoal_guidance PUBLIC Eigen3::Eigen shoal_common PRIVATE Boost::headers fmt::fmt)

add_library(shoal_control
  control/gains.cpp
  control/path_following.cpp
  control/formation.cpp
  control/gathering.cpp
  control/avoidance.cpp
)
target_include_directories(shoal_control PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(shoal_control PUBLIC shoal_vehicle shoal_guidance PRIVATE yaml-cpp fmt::fmt)

# Certified gains (issue 5): comparison systems, synthesis, Monte Carlo verification.
add_library(shoal_design
  design/uncertainty.cpp
  design/comparison.cpp
  design/formation_model.cpp
  design/gathering_model.cpp
  design/laws.cpp
  design/path_following_model.cpp
  design/verify.cpp
  design/basis_search.cpp
  design/lifted.cpp
  design/window.cpp
  design/synthesis.cpp
  design/certificate_io.cpp
)
target_include_directories(shoal_design PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(shoal_design PUBLIC shoal_control PRIVATE yaml-cpp fmt::fmt NLopt::nlopt)

# Per-AUV discrete-event executive: supervisors at run time, messages, decisions.
add_library(shoal_mission
  mission/supervisor.cpp
  mission/link.cpp
  mission/relay_role.cpp
)
target_include_directories(shoal_mission PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(shoal_mission PUBLIC shoal_des shoal_control)

add_library(shoal_sim
  sim/follow.cpp
  sim/formation.cpp
  sim/range_sensor.cpp
  sim/executive_setup.cpp
  sim/executive_world.cpp
  sim/executive_link.cpp
  sim/executive_decide.cpp
  sim/executive_laws.cpp
  sim/mission_output.cpp
  sim/mission_setup.cpp
)
target_include_directories(shoal_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(shoal_sim PUBLIC shoal_control shoal_mission shoal_scenario nlohmann_json::nlohmann_json)

# Figures and summaries from what sim wrote; depends on nothing of the simulation.
add_library(shoal_report
  report/figure.cpp
  report/coverage.cpp
  report/result_folder.cpp
)
target_include_directories(shoal_report PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(shoal_report PUBLIC shoal_common PRIVATE PkgConfig::CAIRO fmt::fmt)

# Scenario files: data model, loader, writer (echo), and built-in copies of the
# shipped scenarios and the files they reference (regenerated whenever one of
# them changes), so `shoal run` works from any folder.
set(SHOAL_BUILTIN_FILES
  scenarios/paper_sec4.yaml
  scenarios/link_outage.yaml
  scenarios/blocked_lane.yaml
  models/vehicles/paper_auv.yaml
  models/gains/hand_tuned.yaml
  models/gains/mission.yaml
  models/des/leader_plant.yaml
  models/des/leader_spec.yaml
  models/des/follower_plant.yaml
  models/des/follower_spec.yaml
  models/des/relay_plant.yaml
  models/des/relay_spec.yaml
)
list(TRANSFORM SHOAL_BUILTIN_FILES PREPEND "${PROJECT_SOURCE_DIR}/" OUTPUT_VARIABLE shoal_builtin_deps)
string(REPLACE ";" "," shoal_builtin_arg "${SHOAL_BUILTIN_FILES}")
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/scenario/builtin_files.cpp
  COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -DFILES=${shoal_builtin_arg}
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/scenario/builtin_files.cpp -P ${CMAKE_CURRENT_SOURCE_DIR}/scenario/embed.cmake
  DEPENDS ${shoal_builtin_deps} ${CMAKE_CURRENT_SOURCE_DIR}/scenario/embed.cmake
  COMMENT "Embedding the shipped scenarios and models"
  VERBATIM)
add_library(shoal_scenario
  scenario/scenario.cpp
  scenario/scenario_io.cpp
  scenario/family.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/scenario/builtin_files.cpp
)
target_include_directories(shoal_scenario PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(shoal_scenario PUBLIC shoal_vehicle shoal_guidance shoal_control shoal_des
  PRIVATE yaml-cpp fmt::fmt)
target_compile_definitions(shoal_scenario PRIVATE SHOAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Command-line values checked like scenario values (numbers in ranges, seeds,
# files found as a scenario's references are); a library so the fuzzers reach it.
add_library(shoal_cli_args cli/arguments.cpp)
target_include_directories(shoal_cli_args PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(shoal_cli_args PUBLIC shoal_scenario PRIVATE fmt::fmt)
target_compile_definitions(shoal_cli_args PRIVATE SHOAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

if(NOT SHOAL_FUZZ)
  add_executable(shoal
    cli/main.cpp
    cli/des_commands.cpp
    cli/vehicle_commands.cpp
    cli/motion_commands.cpp
    cli/run_command.cpp
    cli/design_commands.cpp
    cli/output.cpp
  )
  target_link_libraries(shoal PRIVATE shoal_des CLI11::CLI11 nlohmann_json::nlohmann_json)
  target_link_libraries(shoal PRIVATE shoal_cli_args shoal_vehicle shoal_sim shoal_scenario shoal_report shoal_design yaml-cpp)
  target_compile_definitions(shoal PRIVATE SHOAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  set_target_properties(shoal PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
endif()
