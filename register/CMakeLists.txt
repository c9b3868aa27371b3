plantrec_add_module(register
  SOURCES alignment_quality.cpp fpfh.cpp fpfh_matching.cpp gnc_icp.cpp hypothesis_ranking.cpp paper_method.cpp plain_icp.cpp
          pose_hypotheses.cpp turn_constraint.cpp
          point_to_plane_icp.cpp registration.cpp registration_result.cpp robust_pose.cpp voxel_hash_map.cpp
  DEPS plantrec_capture)
target_link_libraries(plantrec_register PRIVATE plantrec_pcl)
