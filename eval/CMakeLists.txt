plantrec_add_module(eval
  SOURCES model_error.cpp pose_error.cpp reconstruction_evaluation.cpp trait_error.cpp trajectory_error.cpp
  DEPS plantrec_capture plantrec_traits plantrec_sim)
target_link_libraries(plantrec_eval PRIVATE nlohmann_json::nlohmann_json)
