plantrec_add_module(capture
  SOURCES
    allocator_tuning.cpp atomic_file.cpp camera.cpp crop.cpp depth_smoothing.cpp depth_statistics.cpp depth_to_cloud.cpp excess_green.cpp jpeg_codec.cpp npy_depth.cpp png_codec.cpp scan_init.cpp flying_pixels.cpp image_io.cpp
    gltf_io.cpp intrinsics_json.cpp kd_tree_search.cpp neighbour_grid.cpp normals.cpp voxel_cells.cpp outlier_removal.cpp pixel_rays.cpp plant_axis.cpp ply_io.cpp point_cloud.cpp random.cpp scan.cpp
    scan_native.cpp scan_open3d.cpp scan_tum.cpp segmentation.cpp surface_model.cpp trajectory.cpp
    triangle_mesh.cpp turntable_axis.cpp view_preprocessing.cpp voxel_downsample.cpp
  DEPS Eigen3::Eigen opencv_core opencv_imgproc PNG::PNG JPEG::JPEG OpenMP::OpenMP_CXX)
target_link_libraries(plantrec_capture PRIVATE plantrec_pcl nlohmann_json::nlohmann_json TinyGLTF::TinyGLTF)
