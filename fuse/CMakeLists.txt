# Placeholder until the module's issue lands: the target exists so the layout is real.
add_library(plantrec_fuse INTERFACE)
target_link_libraries(plantrec_fuse INTERFACE plantrec_capture)
