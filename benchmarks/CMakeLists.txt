find_package(benchmark REQUIRED)

# Google Benchmark programs; results and commands are recorded in docs/benchmarks.md.
add_executable(bench_consistency_graph bench_consistency_graph.cpp)
target_link_libraries(bench_consistency_graph PRIVATE concord_core concord_registration
                      benchmark::benchmark)
concord_target_defaults(bench_consistency_graph)

add_executable(bench_clique bench_clique.cpp)
target_link_libraries(bench_clique PRIVATE concord_core concord_solvers concord_registration
                      benchmark::benchmark)
concord_target_defaults(bench_clique)

add_executable(radar_pairs radar_pairs.cpp)
target_link_libraries(radar_pairs PRIVATE concord_radar_gicp concord_sim)
concord_target_defaults(radar_pairs)

add_executable(bench_loop_invariant bench_loop_invariant.cpp)
target_link_libraries(bench_loop_invariant PRIVATE concord_pose_graph benchmark::benchmark)
concord_target_defaults(bench_loop_invariant)

add_executable(velodyne_gicp velodyne_gicp.cpp)
target_link_libraries(velodyne_gicp PRIVATE concord_radar_gicp concord_pcl_gicp concord_io)
concord_target_defaults(velodyne_gicp)

# Diagnosis, not a timing: why the wrong loop closures a strategy keeps survive (docs/results.md).
add_executable(posegraph_surviving_outliers posegraph_surviving_outliers.cpp)
target_link_libraries(posegraph_surviving_outliers PRIVATE concord_pose_graph concord_io)
concord_target_defaults(posegraph_surviving_outliers)

# Diagnosis, not a timing: GICP's covariances against the residuals at the ground truth.
add_executable(covariance_calibration covariance_calibration.cpp)
target_link_libraries(covariance_calibration PRIVATE concord_radar_gicp concord_sim)
concord_target_defaults(covariance_calibration)

# Diagnosis, not a timing: odometry's motion priors against the ground truth.
add_executable(prior_calibration prior_calibration.cpp)
target_link_libraries(prior_calibration PRIVATE concord_radar_gicp concord_sim)
concord_target_defaults(prior_calibration)
