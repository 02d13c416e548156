# Problem instances, each its own folder and target (DESIGN.md §1): radar_gicp, registration,
# pose_graph, sim. They are added here as they land.
add_subdirectory(registration)
add_subdirectory(pose_graph)
add_subdirectory(sim)
add_subdirectory(radar_gicp)
