# concord::registration — rigid/similarity registration from putative 3D correspondences.
add_library(concord_registration
  src/synthetic.cpp
)
add_library(concord::registration ALIAS concord_registration)
set_target_properties(concord_registration PROPERTIES EXPORT_NAME registration
                      OUTPUT_NAME concord_registration)
target_include_directories(concord_registration PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(concord_registration PUBLIC concord_core concord_solvers)
concord_target_defaults(concord_registration)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS concord_registration EXPORT concordTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
