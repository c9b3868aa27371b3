plantrec_add_module(report
  SOURCES batch_summary.cpp camera_plot.cpp html_text.cpp model_pictures.cpp reconstruction_report.cpp report_json.cpp
  DEPS plantrec_capture plantrec_sim)
target_link_libraries(plantrec_report PRIVATE nlohmann_json::nlohmann_json opencv_core opencv_imgproc)
