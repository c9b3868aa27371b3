# Placeholder until the module's issue lands: the target exists so the layout is real.
add_library(plantrec_sim INTERFACE)
target_link_libraries(plantrec_sim INTERFACE plantrec_capture)
