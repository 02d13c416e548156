# concord::radar_gicp — 4D radar GICP with PCM inside the ICP loop (DESIGN.md §3, issue #5).
concord_add_library(radar_gicp ${CMAKE_CURRENT_SOURCE_DIR}/include
  src/point_covariance.cpp
  src/gicp_factor.cpp
  src/gicp.cpp
)
target_link_libraries(concord_radar_gicp PUBLIC concord_core concord_solvers Ceres::ceres)
