# The full command line (full_cli.cpp and every cmd_*.cpp) as the module libconcord_cli.so, and
# the thin `concord` executable (main.cpp) that runs `clique` itself and loads the module for the
# rest (main.cpp says why). Both look for modules in the executable's directory (build tree) and
# in this path relative to it (installed).
file(RELATIVE_PATH concord_plugin_dir_from_bin
     ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_LIBDIR}/concord)

# What both the module and the executable run (the command-line plumbing and `clique`), compiled
# once, position-independent for the module.
add_library(concord_cli_shared OBJECT cli_common.cpp table.cpp cmd_clique.cpp)
target_link_libraries(concord_cli_shared PRIVATE concord_core concord_io concord_solvers
                      CLI11::CLI11)
set_target_properties(concord_cli_shared PROPERTIES
  POSITION_INDEPENDENT_CODE ON CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
concord_target_defaults(concord_cli_shared)

add_library(concord_cli MODULE
  full_cli.cpp
  $<TARGET_OBJECTS:concord_cli_shared>
  cmd_info.cpp
  cmd_bench_clique.cpp
  cmd_simulate.cpp
  cmd_import.cpp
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
  posegraph_plot.cpp
  evaluated_run.cpp
  odometry_options.cpp
  odometry_runner.cpp
  sequence_source.cpp
  metrics_json.cpp
  interrupt.cpp
  progress.cpp
  pcl_gicp_baseline.cpp
)
target_link_libraries(concord_cli PRIVATE concord_core concord_io concord_solvers concord_registration concord_pose_graph
                      concord_sim concord_eval concord_radar_gicp
                      CLI11::CLI11)
set_target_properties(concord_cli PROPERTIES
  PREFIX "lib" OUTPUT_NAME concord_cli
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
concord_target_defaults(concord_cli)
target_compile_definitions(concord_cli PRIVATE
  CONCORD_PLUGIN_DIR_FROM_BIN="${concord_plugin_dir_from_bin}")
# PCL's GICP baseline is a plugin of its own (pcl_gicp_plugin.h).
add_dependencies(concord_cli concord_pcl_gicp_plugin)
install(TARGETS concord_cli LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/concord)

add_executable(concord main.cpp $<TARGET_OBJECTS:concord_cli_shared>)
target_link_libraries(concord PRIVATE concord_core concord_io concord_solvers CLI11::CLI11)
concord_target_defaults(concord)
target_compile_definitions(concord PRIVATE
  CONCORD_PLUGIN_DIR_FROM_BIN="${concord_plugin_dir_from_bin}")
add_dependencies(concord concord_cli)
install(TARGETS concord RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
