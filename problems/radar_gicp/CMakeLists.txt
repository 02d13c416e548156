# concord::radar_gicp — 4D radar GICP with PCM inside the ICP loop (DESIGN.md §3, issue #5).
concord_add_library(radar_gicp ${CMAKE_CURRENT_SOURCE_DIR}/include
  src/point_covariance.cpp
  src/gicp_factor.cpp
  src/registration_cost.cpp
  src/gicp.cpp
  src/prediction_gate.cpp
  src/ego_velocity.cpp
  src/doppler_sign.cpp
  src/odometry.cpp
  src/pcl_gicp_params.cpp
  src/pcl_gicp_plugin_loader.cpp
)
target_link_libraries(concord_radar_gicp PUBLIC concord_core concord_solvers Ceres::ceres)

# concord::pcl_gicp — PCL's GICP as the peer baseline, apart so concord::radar_gicp stays PCL-free.
concord_add_library(pcl_gicp ${CMAKE_CURRENT_SOURCE_DIR}/include src/pcl_gicp.cpp)
target_include_directories(concord_pcl_gicp SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_link_libraries(concord_pcl_gicp PUBLIC concord_radar_gicp PRIVATE pcl_common pcl_registration)
# GCC 12 flags an Eigen SSE load inside PCL's GICP templates (-Warray-bounds, a known false
# positive of Eigen's packet loads on Vector3f); our own code stays under the full warning set.
set_source_files_properties(src/pcl_gicp.cpp PROPERTIES COMPILE_OPTIONS "-Wno-array-bounds")

# The same baseline as a plugin the CLI loads with dlopen when `pcl-gicp` is asked for
# (pcl_gicp_plugin.h: linking PCL costs every process about half its start-up). Built next to
# the executables, installed under <libdir>/concord; the CLI looks in both places.
add_library(concord_pcl_gicp_plugin MODULE src/pcl_gicp_plugin.cpp)
target_link_libraries(concord_pcl_gicp_plugin PRIVATE concord_pcl_gicp)
set_target_properties(concord_pcl_gicp_plugin PROPERTIES
  PREFIX "lib" OUTPUT_NAME concord_pcl_gicp_plugin
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
concord_target_defaults(concord_pcl_gicp_plugin)
install(TARGETS concord_pcl_gicp_plugin LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/concord)
