find_package(GTest REQUIRED)
include(GoogleTest)

# One test executable per library folder; each test case is registered with CTest.
function(concord_test_executable name)
  add_executable(${name} ${ARGN})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE CONCORD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(${name} PRIVATE GTest::gtest GTest::gtest_main)
  concord_target_defaults(${name})
  gtest_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 60)
endfunction()

concord_test_executable(core_tests
  core/test_result.cpp
  core/test_point_cloud.cpp
  core/test_correspondence.cpp
  core/test_invariants.cpp
  core/test_consistency_graph.cpp
  core/test_robust_loss.cpp
  core/test_rejection.cpp
  radar/test_measurement_model.cpp
  core/test_kdtree.cpp
  core/test_umeyama.cpp
  core/test_shared_module.cpp
)
target_link_libraries(core_tests PRIVATE concord_core)
# A module for the shared-module loader's test to find.
add_library(concord_test_module MODULE core/test_module.cpp)
set_target_properties(concord_test_module PROPERTIES
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/test_modules)
target_compile_definitions(core_tests PRIVATE
  CONCORD_TEST_MODULE_DIR="${CMAKE_CURRENT_BINARY_DIR}/test_modules")
add_dependencies(core_tests concord_test_module)

concord_test_executable(io_tests
  io/test_json.cpp
  io/test_dimacs.cpp
  io/test_pcd.cpp
  io/test_trajectory.cpp
  io/test_scan_io.cpp
  io/test_sequence.cpp
  io/test_ply.cpp
  io/test_rosbag.cpp
  io/test_time_order.cpp
)
target_link_libraries(io_tests PRIVATE concord_io)
# The bag reader's decompressors are private to concord::io; their tests read them directly.
target_include_directories(io_tests PRIVATE ${PROJECT_SOURCE_DIR}/src/io)

# Every file reader against seeded mutations of valid files.
concord_test_executable(fuzz_tests io/test_reader_fuzz.cpp)
target_link_libraries(fuzz_tests PRIVATE concord_io concord_registration concord_pose_graph)

concord_test_executable(solvers_tests
  solvers/test_degeneracy.cpp
  solvers/test_clique_solvers.cpp
  solvers/test_clique_local_search.cpp
  solvers/test_deadline.cpp
  solvers/test_ceres_loss.cpp
  solvers/test_dimacs_instances.cpp
  solvers/test_gnc.cpp
)
target_link_libraries(solvers_tests PRIVATE concord_solvers concord_io)
# The local search is internal to the solvers (no public header); its test reads it directly.
target_include_directories(solvers_tests PRIVATE ${PROJECT_SOURCE_DIR}/solvers/src)

# PCL's PCD reader as the oracle for concord's own.
concord_test_executable(pcl_oracle_tests io/test_pcd_vs_pcl.cpp)
target_include_directories(pcl_oracle_tests SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_link_libraries(pcl_oracle_tests PRIVATE concord_io pcl_common pcl_io)

concord_test_executable(sim_tests sim/test_simulator.cpp)
target_link_libraries(sim_tests PRIVATE concord_sim)

concord_test_executable(eval_tests eval/test_trajectory_metrics.cpp eval/test_rejection_by_label.cpp)
target_link_libraries(eval_tests PRIVATE concord_eval)

concord_test_executable(radar_gicp_tests radar_gicp/test_gicp_factor.cpp radar_gicp/test_gicp.cpp
                        radar_gicp/test_odometry.cpp radar_gicp/test_simulated_pairs.cpp
                        radar_gicp/test_prediction_gate.cpp)
target_link_libraries(radar_gicp_tests PRIVATE concord_radar_gicp concord_pcl_gicp concord_sim concord_io concord_eval)
# The prediction and body gates are internal to align(); their test reads them directly.
target_include_directories(radar_gicp_tests PRIVATE ${PROJECT_SOURCE_DIR}/problems/radar_gicp/src)
target_compile_definitions(radar_gicp_tests PRIVATE
  CONCORD_TEST_PLUGIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
add_dependencies(radar_gicp_tests concord_pcl_gicp_plugin)

concord_test_executable(registration_tests registration/test_registration.cpp
                        registration/test_registration_parts.cpp)
target_link_libraries(registration_tests PRIVATE concord_registration)

concord_test_executable(pose_graph_tests pose_graph/test_pose_graph.cpp pose_graph/test_edge_factor.cpp)
target_link_libraries(pose_graph_tests PRIVATE concord_pose_graph)

concord_test_executable(cli_tests cli/test_cli.cpp)
target_link_libraries(cli_tests PRIVATE concord_io)
target_compile_definitions(cli_tests PRIVATE CONCORD_CLI="$<TARGET_FILE:concord>")
add_dependencies(cli_tests concord)

# README's library tour is this file, compiled and run; a second test keeps README in sync.
add_executable(readme_example readme_example.cpp)
target_link_libraries(readme_example PRIVATE concord_core concord_solvers concord_registration)
concord_target_defaults(readme_example)
add_test(NAME readme_example COMMAND readme_example)
set_tests_properties(readme_example PROPERTIES PASS_REGULAR_EXPRESSION "precision 1, recall 1\n")
add_test(NAME readme_example_in_sync
         COMMAND ${CMAKE_COMMAND} -DREADME=${PROJECT_SOURCE_DIR}/README.md
                 -DEXAMPLE=${CMAKE_CURRENT_SOURCE_DIR}/readme_example.cpp
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_readme_example.cmake)

# find_package(concord) from an outside project against an installed copy. Not in the
# sanitizer build: its installed libraries need the sanitizer runtime the consumer lacks.
if(NOT CONCORD_SANITIZE)
add_test(NAME install_consumer
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR}
                 -DCONSUMER_SOURCE=${CMAKE_CURRENT_SOURCE_DIR}/install_consumer
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install_consumer_work
                 -DDATA_DIR=${PROJECT_SOURCE_DIR}/../shared/data
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/install_consumer/run.cmake)
set_tests_properties(install_consumer PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE)
endif()
