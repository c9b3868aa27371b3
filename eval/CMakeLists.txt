# Placeholder until the module's issue lands: the target exists so the layout is real.
add_library(plantrec_eval INTERFACE)
target_link_libraries(plantrec_eval INTERFACE plantrec_capture)
