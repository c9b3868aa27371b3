plantrec_add_module(sim
  SOURCES broadleaf_generator.cpp color_camera.cpp plant_generator.cpp plant_geometry.cpp plant_species.cpp plant_traits.cpp
          ray_scene.cpp scan_simulation.cpp sensor_fit.cpp surroundings.cpp tof_sensor.cpp tof_sensor_model.cpp view_planner.cpp
  DEPS plantrec_capture)
target_link_libraries(plantrec_sim PRIVATE nlohmann_json::nlohmann_json embree)
