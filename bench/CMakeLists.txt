add_executable(plantrec_bench bench_main.cpp bench_capture.cpp bench_fuse.cpp bench_noise.cpp bench_register.cpp bench_sim.cpp bench_sim_realism.cpp bench_speed.cpp bench_traits.cpp)
target_compile_options(plantrec_bench PRIVATE ${PLANTREC_WARNINGS})
target_compile_definitions(plantrec_bench PRIVATE PLANTREC_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data"
                           PLANTREC_BINARY="$<TARGET_FILE:plantrec>")  # speed: the whole CLI call
add_dependencies(plantrec_bench plantrec)
target_link_libraries(plantrec_bench PRIVATE plantrec_fuse plantrec_sim plantrec_register plantrec_eval plantrec_traits plantrec_capture CLI11::CLI11
                      OpenMP::OpenMP_CXX)
