add_executable(plantrec main.cpp common.cpp command_info.cpp command_cloud.cpp command_plant.cpp command_simulate.cpp command_register.cpp command_reconstruct.cpp command_stats.cpp command_init_scan.cpp command_traits.cpp command_report.cpp)
target_compile_options(plantrec PRIVATE ${PLANTREC_WARNINGS})
target_link_libraries(plantrec PRIVATE plantrec_capture plantrec_sim plantrec_register plantrec_fuse
                      plantrec_eval plantrec_traits plantrec_report CLI11::CLI11 nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX)
# `cmake --install build --prefix ~/.local` puts the command in ~/.local/bin; the sensor presets
# and ready plants go to share/plantrec beside it.
include(GNUInstallDirs)
install(TARGETS plantrec RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/assets/ DESTINATION ${CMAKE_INSTALL_DATADIR}/plantrec)
