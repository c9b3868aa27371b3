plantrec_add_module(eval
  SOURCES model_error.cpp pose_error.cpp reconstruction_evaluation.cpp trajectory_error.cpp
  DEPS plantrec_capture)
target_link_libraries(plantrec_eval PRIVATE plantrec_pcl nlohmann_json::nlohmann_json)
