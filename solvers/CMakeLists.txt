# concord::solvers — clique solvers (Boost.Graph) and robust-estimation adapters (Ceres).
add_library(concord_solvers
  src/degeneracy.cpp
  src/boost_graph_view.cpp
  src/greedy_clique.cpp
  src/greedy_solver.cpp
  src/exact_clique.cpp
  src/kcore_solver.cpp
  src/bron_kerbosch_solver.cpp
  src/clique_solvers.cpp
  src/ceres_loss.cpp
)
add_library(concord::solvers ALIAS concord_solvers)
set_target_properties(concord_solvers PROPERTIES EXPORT_NAME solvers OUTPUT_NAME concord_solvers)
target_include_directories(concord_solvers PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(concord_solvers PUBLIC concord_core Boost::boost Ceres::ceres)
concord_target_defaults(concord_solvers)

install(TARGETS concord_solvers EXPORT concordTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
