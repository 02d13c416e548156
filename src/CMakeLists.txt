# concord::core — the framework abstractions (Eigen + standard library only).
add_library(concord_core
  core/result.cpp
  core/params.cpp
  core/correspondence.cpp
  core/invariant.cpp
  core/euclidean_invariant.cpp
  core/mahalanobis_invariant.cpp
  core/consistency_graph.cpp
  core/clique.cpp
  core/robust_loss.cpp
  core/rejection.cpp
  geometry/se3.cpp
  geometry/point_cloud.cpp
  radar/measurement_model.cpp
)
add_library(concord::core ALIAS concord_core)
set_target_properties(concord_core PROPERTIES EXPORT_NAME core OUTPUT_NAME concord_core)
target_include_directories(concord_core PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(concord_core PUBLIC Eigen3::Eigen Threads::Threads)
concord_target_defaults(concord_core)

# concord::io — file formats: JSON, DIMACS graphs, trajectories, scans (binary, CSV, PCD) and
# sequence folders. Eigen and the standard library only (see src/io/pcd.cpp for why PCD is
# read without PCL).
add_library(concord_io
  io/json.cpp
  io/dimacs.cpp
  io/trajectory.cpp
  io/scan_io.cpp
  io/pcd.cpp
  io/sequence.cpp
  io/flat_yaml.cpp
  io/svg.cpp
)
add_library(concord::io ALIAS concord_io)
set_target_properties(concord_io PROPERTIES EXPORT_NAME io OUTPUT_NAME concord_io)
target_link_libraries(concord_io PUBLIC concord_core)
concord_target_defaults(concord_io)

install(TARGETS concord_core concord_io concord_build_options EXPORT concordTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
