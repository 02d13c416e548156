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
  pcl_gicp_baseline.cpp
)
target_link_libraries(concord PRIVATE concord_core concord_io concord_solvers concord_registration concord_pose_graph
                      concord_sim concord_eval concord_radar_gicp
                      CLI11::CLI11)
concord_target_defaults(concord)
# PCL's GICP baseline is a plugin (pcl_gicp_plugin.h), loaded from the executable's directory
# (build tree) or from this path relative to it (installed).
file(RELATIVE_PATH concord_plugin_dir_from_bin
     ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_LIBDIR}/concord)
target_compile_definitions(concord PRIVATE
  CONCORD_PLUGIN_DIR_FROM_BIN="${concord_plugin_dir_from_bin}")
add_dependencies(concord concord_pcl_gicp_plugin)
install(TARGETS concord RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
