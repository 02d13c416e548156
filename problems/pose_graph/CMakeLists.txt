# concord::pose_graph — loop-closure rejection (PCM) and pose-graph optimisation (Ceres, SuiteSparse).
concord_add_library(pose_graph ${CMAKE_CURRENT_SOURCE_DIR}/include
  src/pose_graph.cpp
  src/optimizer.cpp
  src/edge_factor.cpp
  src/loop_invariant.cpp
  src/calibration.cpp
  src/outliers.cpp
  src/solve.cpp
  src/leave_one_out.cpp
)
target_link_libraries(concord_pose_graph PUBLIC concord_core concord_solvers concord_io Ceres::ceres)
