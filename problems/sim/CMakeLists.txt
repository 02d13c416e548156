# concord::sim — the open-pit-mine 4D radar simulator (DESIGN.md §7, docs/simulator.md).
concord_add_library(sim ${CMAKE_CURRENT_SOURCE_DIR}/include
  src/sim_params.cpp
  src/open_pit_mine.cpp
  src/drive_path.cpp
  src/radar_simulator.cpp
  src/simulator.cpp
  src/scene_plot.cpp
  src/sim_source.cpp
)
target_link_libraries(concord_sim PUBLIC concord_core concord_io)
