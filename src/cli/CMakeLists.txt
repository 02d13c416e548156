# The `concord` command-line tool (build/bin/concord).
add_executable(concord
  main.cpp
  cli_common.cpp
  table.cpp
  cmd_info.cpp
  cmd_clique.cpp
  cmd_bench_clique.cpp
  cmd_simulate.cpp
  cmd_eval.cpp
  cmd_register.cpp
  cmd_match.cpp
  cmd_bench_match.cpp
  cmd_posegraph.cpp
  cmd_odometry.cpp
  cmd_compare.cpp
  cmd_sweep.cpp
  sweep_grid.cpp
  sweep_plot.cpp
  compare_plots.cpp
  evaluated_run.cpp
  odometry_options.cpp
  odometry_runner.cpp
  sequence_source.cpp
  metrics_json.cpp
  interrupt.cpp
  progress.cpp
)
target_link_libraries(concord PRIVATE concord_core concord_io concord_solvers concord_registration concord_pose_graph
                      concord_sim concord_eval concord_radar_gicp concord_pcl_gicp
                      CLI11::CLI11)
concord_target_defaults(concord)
install(TARGETS concord RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
