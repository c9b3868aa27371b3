plantrec_add_module(traits
  SOURCES leaf_measurement.cpp leaf_split.cpp organ_segmentation.cpp plant_measurement.cpp soil_reference.cpp traits_output.cpp voxel_graph.cpp
  DEPS plantrec_capture)
target_link_libraries(plantrec_traits PRIVATE plantrec_pcl nlohmann_json::nlohmann_json)
