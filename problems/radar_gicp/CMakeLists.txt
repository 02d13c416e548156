# concord::radar_gicp — 4D radar GICP with PCM inside the ICP loop (DESIGN.md §3, issue #5).
concord_add_library(radar_gicp ${CMAKE_CURRENT_SOURCE_DIR}/include
  src/point_covariance.cpp
  src/gicp_factor.cpp
  src/registration_cost.cpp
  src/gicp.cpp
  src/ego_velocity.cpp
  src/odometry.cpp
)
target_link_libraries(concord_radar_gicp PUBLIC concord_core concord_solvers Ceres::ceres)

# concord::pcl_gicp — PCL's GICP as the peer baseline, apart so concord::radar_gicp stays PCL-free.
concord_add_library(pcl_gicp ${CMAKE_CURRENT_SOURCE_DIR}/include src/pcl_gicp.cpp)
target_include_directories(concord_pcl_gicp SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_link_libraries(concord_pcl_gicp PUBLIC concord_radar_gicp PRIVATE pcl_common pcl_registration)
# GCC 12 flags an Eigen SSE load inside PCL's GICP templates (-Warray-bounds, a known false
# positive of Eigen's packet loads on Vector3f); our own code stays under the full warning set.
set_source_files_properties(src/pcl_gicp.cpp PROPERTIES COMPILE_OPTIONS "-Wno-array-bounds")
