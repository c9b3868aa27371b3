find_package(GTest REQUIRED)
include(GoogleTest)

# Real data sets live beside the repository (../shared/data); tests skip where it is absent.
set(PLANTREC_SHARED_DATA "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH "shared test data")

add_library(plantrec_test_support STATIC test_support.cpp)
target_compile_definitions(plantrec_test_support PRIVATE
  PLANTREC_SHARED_DATA="${PLANTREC_SHARED_DATA}" PLANTREC_BINARY="$<TARGET_FILE:plantrec>")
target_link_libraries(plantrec_test_support PUBLIC plantrec_capture GTest::gtest PRIVATE plantrec_pcl)
add_dependencies(plantrec_test_support plantrec)

# plantrec_add_test(<name> SOURCES ... DEPS ...): one executable per module under test.
function(plantrec_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_compile_options(${name} PRIVATE ${PLANTREC_WARNINGS})
  target_link_libraries(${name} PRIVATE ${T_DEPS} plantrec_test_support GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE PLANTREC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

plantrec_add_test(test_capture SOURCES test_capture_camera.cpp test_capture_scan.cpp
                  test_capture_preprocess.cpp test_capture_ply.cpp test_capture_pcl_parity.cpp test_capture_image_codecs.cpp
                  DEPS plantrec_capture plantrec_pcl opencv_imgcodecs)
plantrec_add_test(test_sim SOURCES test_sim_sensor.cpp test_sim_daylight.cpp test_sim_plants.cpp test_sim_scan.cpp
                  DEPS plantrec_sim OpenMP::OpenMP_CXX)
plantrec_add_test(test_register SOURCES test_register.cpp
                  DEPS plantrec_register plantrec_sim plantrec_eval OpenMP::OpenMP_CXX)
plantrec_add_test(test_fuse SOURCES test_fuse.cpp DEPS plantrec_fuse plantrec_eval plantrec_sim)
plantrec_add_test(test_traits SOURCES test_traits.cpp DEPS plantrec_traits plantrec_eval plantrec_sim)
plantrec_add_test(test_cli SOURCES test_cli.cpp test_robustness.cpp test_batch.cpp DEPS plantrec_capture plantrec_report opencv_imgcodecs)
target_compile_definitions(test_cli PRIVATE PLANTREC_BINARY_FOR_TESTS="$<TARGET_FILE:plantrec>")

# The batch workflow through a real engine — Snakemake locally, and Snakemake on a single-node
# Slurm that the test starts (munge, slurmctld, slurmd) — and the report in a real headless
# browser (chromium). Each says why and exits 77 (skipped) where the machine cannot.
add_test(NAME workflow.local_batch COMMAND bash ${PROJECT_SOURCE_DIR}/tests/workflow/batch_test.sh local $<TARGET_FILE:plantrec>)
add_test(NAME workflow.slurm_batch COMMAND bash ${PROJECT_SOURCE_DIR}/tests/workflow/batch_test.sh slurm $<TARGET_FILE:plantrec>)
add_test(NAME report.in_browser COMMAND bash ${PROJECT_SOURCE_DIR}/tests/report/browser_test.sh $<TARGET_FILE:plantrec>)
set_tests_properties(workflow.local_batch workflow.slurm_batch report.in_browser PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900)

# What the compiler cannot check: internal headers stay in their module, modules include only
# what is upstream of them, no header pulls in PCL.
add_test(NAME layout.includes COMMAND python3 ${PROJECT_SOURCE_DIR}/tests/layout/check_includes.py ${PROJECT_SOURCE_DIR})
