# Placeholder until the module's issue lands: the target exists so the layout is real.
add_library(plantrec_register INTERFACE)
target_link_libraries(plantrec_register INTERFACE plantrec_capture)
