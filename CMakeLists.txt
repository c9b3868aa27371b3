cmake_minimum_required(VERSION 3.18)
# PCL's CMake config pulls in VTK, whose MPI target needs the C language.
project(plantrec VERSION 0.1.0 LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(PLANTREC_BUILD_TESTS "Build the GoogleTest suite" ON)
option(PLANTREC_BUILD_BENCH "Build the benchmark executable" ON)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)  # imgcodecs: the tests only
# Images through libpng and libjpeg(-turbo) directly (capture/image_codecs.hpp says why).
find_package(PNG REQUIRED)
find_package(JPEG REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(PCL 1.10 REQUIRED COMPONENTS common kdtree search filters features
             keypoints registration sample_consensus segmentation surface io)
find_package(embree 3 REQUIRED)
find_package(Ceres REQUIRED)
find_package(VTK REQUIRED COMPONENTS CommonCore CommonDataModel FiltersCore)  # mesh decimation (fuse/)
find_package(TinyGLTF REQUIRED)  # Debian ships the implementation as libtinygltf.so

# Warnings for our code only; third-party headers come in as SYSTEM includes. The set KISS-ICP
# builds with (its cmake/CompilerOptions.cmake: -Wall -Wextra -pedantic -Wcast-align -Wcast-qual
# -Wconversion -Wdisabled-optimization -Woverloaded-virtual; sign conversions left out as there),
# plus -Wshadow, and errors by default: the build machines are Debian 12's GCC 12, which the
# code is kept clean on. -DPLANTREC_WERROR=OFF for another compiler whose warnings differ.
option(PLANTREC_WERROR "Treat warnings in plantrec's own code as errors" ON)
set(PLANTREC_WARNINGS -Wall -Wextra -pedantic -Wshadow -Wnon-virtual-dtor -Wcast-align -Wcast-qual -Wconversion
    -Wno-sign-conversion -Wdisabled-optimization -Woverloaded-virtual -Wno-unused-parameter)
if(PLANTREC_WERROR)
  list(APPEND PLANTREC_WARNINGS -Werror)
endif()

# plantrec_add_module(<name> SOURCES ... DEPS ...): one static library per module,
# headers beside sources, included from the repository root ("capture/camera.hpp").
function(plantrec_add_module name)
  cmake_parse_arguments(M "" "" "SOURCES;DEPS" ${ARGN})
  add_library(plantrec_${name} STATIC ${M_SOURCES})
  target_include_directories(plantrec_${name} PUBLIC ${PROJECT_SOURCE_DIR})
  target_compile_options(plantrec_${name} PRIVATE ${PLANTREC_WARNINGS})
  target_link_libraries(plantrec_${name} PUBLIC ${M_DEPS})
endfunction()

# PCL as an interface target, linked privately by the modules that use it in .cpp files.
add_library(plantrec_pcl INTERFACE)
target_include_directories(plantrec_pcl SYSTEM INTERFACE ${PCL_INCLUDE_DIRS})
target_compile_definitions(plantrec_pcl INTERFACE ${PCL_DEFINITIONS})
# GCC 12 reports Eigen's umeyama (instantiated by PCL's registration headers) as reading past a
# Vector3f through its 4-float packet loads: inside Eigen, inlined into every file that includes
# those headers, and not ours to fix.
target_compile_options(plantrec_pcl INTERFACE $<$<CXX_COMPILER_ID:GNU>:-Wno-array-bounds>)
target_link_libraries(plantrec_pcl INTERFACE ${PCL_LIBRARIES})

add_subdirectory(capture)
add_subdirectory(sim)
add_subdirectory(register)
add_subdirectory(fuse)
add_subdirectory(traits)
add_subdirectory(eval)
add_subdirectory(report)
add_subdirectory(cli)

if(PLANTREC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(PLANTREC_BUILD_BENCH)
  add_subdirectory(bench)
endif()
