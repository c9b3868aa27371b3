plantrec_add_module(eval
  SOURCES pose_error.cpp
  DEPS plantrec_capture)
