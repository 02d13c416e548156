# concord::solvers — clique solvers (Boost.Graph) and robust-estimation adapters (Ceres).
concord_add_library(solvers ${CMAKE_CURRENT_SOURCE_DIR}/include
  src/degeneracy.cpp
  src/boost_graph_view.cpp
  src/greedy_clique.cpp
  src/clique_local_search.cpp
  src/greedy_solver.cpp
  src/complement_search.cpp
  src/exact_clique.cpp
  src/kcore_solver.cpp
  src/bron_kerbosch_solver.cpp
  src/clique_solvers.cpp
  src/ceres_loss.cpp
  src/gnc.cpp
  src/pcm.cpp
)
target_link_libraries(concord_solvers PUBLIC concord_core Boost::boost Ceres::ceres)
