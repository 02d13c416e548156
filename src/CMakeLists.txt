# concord::core — the framework abstractions, geometry and the radar measurement model
# (Eigen + standard library only).
concord_add_library(core ${PROJECT_SOURCE_DIR}/include
  core/result.cpp
  core/params.cpp
  core/parallel_for.cpp
  core/correspondence.cpp
  core/invariant.cpp
  core/euclidean_invariant.cpp
  core/mahalanobis_invariant.cpp
  core/consistency_graph.cpp
  core/clique.cpp
  core/robust_loss.cpp
  core/rejection.cpp
  core/shared_module.cpp
  geometry/se3.cpp
  geometry/point_cloud.cpp
  geometry/kdtree.cpp
  geometry/voxel_grid.cpp
  geometry/umeyama.cpp
  radar/measurement_model.cpp
)
target_link_libraries(concord_core PUBLIC Eigen3::Eigen Threads::Threads PRIVATE ${CMAKE_DL_LIBS})

# concord::io — file formats: JSON, DIMACS graphs, trajectories, scans (binary, CSV, PCD),
# sequence folders, ROS 1 bags, flat YAML, SVG. Eigen and the standard library only
# (src/io/pcd.cpp says why PCD is read without PCL). Headers live in include/ with core's.
concord_add_library(io ${PROJECT_SOURCE_DIR}/include
  io/json.cpp
  io/dimacs.cpp
  io/trajectory.cpp
  io/scan_io.cpp
  io/pcd.cpp
  io/ply.cpp
  io/g2o.cpp
  io/rosbag.cpp
  io/bag_recording.cpp
  io/time_order.cpp
  io/lz4_frame.cpp
  io/bzip2.cpp
  io/ros_messages.cpp
  io/sequence.cpp
  io/flat_yaml.cpp
  io/svg.cpp
)
target_link_libraries(concord_io PUBLIC concord_core)

# concord::eval — trajectory metrics (RPE, ATE) as the KITTI devkit and evo define them.
concord_add_library(eval ${PROJECT_SOURCE_DIR}/include
  eval/trajectory_metrics.cpp
  eval/rejection_by_label.cpp
)
target_link_libraries(concord_eval PUBLIC concord_core concord_io)

install(TARGETS concord_build_options EXPORT concordTargets)
