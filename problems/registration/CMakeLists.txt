# concord::registration — rigid/similarity registration from putative 3D correspondences.
concord_add_library(registration ${CMAKE_CURRENT_SOURCE_DIR}/include
  src/synthetic.cpp
  src/scale_estimation.cpp
  src/scale_search.cpp
  src/ransac.cpp
  src/refine.cpp
  src/registration.cpp
  src/correspondence_io.cpp
)
target_link_libraries(concord_registration PUBLIC concord_core concord_solvers concord_io)
