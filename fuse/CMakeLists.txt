plantrec_add_module(fuse
  SOURCES capture_diagnosis.cpp loop_closures.cpp mesh_decimation.cpp model_crop.cpp multiview_refinement.cpp plant_frame.cpp cycle_check.cpp pair_preparation.cpp scan_turn_check.cpp plant_isolation.cpp pose_graph.cpp reconstruction.cpp reconstruction_output.cpp tsdf_mesh.cpp tsdf_volume.cpp uncorroborated_edges.cpp view_consistency.cpp view_preparation.cpp
  DEPS plantrec_register plantrec_capture)
target_link_libraries(plantrec_fuse PRIVATE Ceres::ceres nlohmann_json::nlohmann_json VTK::CommonCore VTK::CommonDataModel VTK::FiltersCore)
