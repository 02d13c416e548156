# concord::sim — the open-pit-mine 4D radar simulator (DESIGN.md §7).
add_library(concord_sim
  src/sim_params.cpp
  src/open_pit_mine.cpp
  src/drive_path.cpp
  src/radar_simulator.cpp
  src/simulator.cpp
  src/scene_plot.cpp
  src/sim_source.cpp
)
add_library(concord::sim ALIAS concord_sim)
set_target_properties(concord_sim PROPERTIES EXPORT_NAME sim OUTPUT_NAME concord_sim)
target_include_directories(concord_sim PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(concord_sim PUBLIC concord_core concord_io)
concord_target_defaults(concord_sim)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS concord_sim EXPORT concordTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
