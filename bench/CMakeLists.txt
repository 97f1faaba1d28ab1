find_package(SQLite3 REQUIRED)

# shoal_des_bench: supervisor synthesis over the Ciolek et al. benchmark
# (Supremica XML in shared/), the textbook models and the families generated
# in code; one child process per instance for honest peak-memory figures.
add_executable(shoal_des_bench des_bench.cpp)
target_link_libraries(shoal_des_bench PRIVATE shoal_des SQLite::SQLite3 CLI11::CLI11)
target_compile_definitions(shoal_des_bench PRIVATE SHOAL_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")

# shoal_follow_bench: simulated seconds per wall second of one vehicle + controller.
add_executable(shoal_follow_bench follow_bench.cpp)
target_link_libraries(shoal_follow_bench PRIVATE shoal_sim)
target_compile_definitions(shoal_follow_bench PRIVATE SHOAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# shoal_mission_bench: the executive's simulated seconds per wall second, 3 to 100 AUVs.
add_executable(shoal_mission_bench mission_bench.cpp)
target_link_libraries(shoal_mission_bench PRIVATE shoal_sim)

# shoal_family_bench: the mission on N seeds of the scenario family (issue 15,
# point 7): the share that covers the area with every bound held, with a 95 %
# Wilson interval, the failure kinds, a reproducing command per failing seed.
add_executable(shoal_family_bench family_bench.cpp)
target_link_libraries(shoal_family_bench PRIVATE shoal_sim shoal_report CLI11::CLI11 fmt::fmt)
