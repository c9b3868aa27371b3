// Internal: conversion between plantrec::PointCloud and PCL clouds. Include only from .cpp
// files that use PCL (PCL headers are slow to compile).
#pragma once

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <Eigen/Geometry>

#include "capture/point_cloud.hpp"

namespace plantrec::detail {

inline pcl::PointCloud<pcl::PointXYZ>::Ptr toPclXYZ(const PointCloud& cloud) {
  pcl::PointCloud<pcl::PointXYZ>::Ptr out(new pcl::PointCloud<pcl::PointXYZ>);
  out->resize(cloud.size());
  for (size_t i = 0; i < cloud.size(); ++i) out->points[i].getVector3fMap() = cloud.points[i];
  out->width = uint32_t(cloud.size());
  out->height = 1;
  out->is_dense = true;
  return out;
}

inline pcl::PointCloud<pcl::PointNormal>::Ptr toPclPointNormal(const PointCloud& cloud) {
  pcl::PointCloud<pcl::PointNormal>::Ptr out(new pcl::PointCloud<pcl::PointNormal>);
  out->resize(cloud.size());
  for (size_t i = 0; i < cloud.size(); ++i) {
    out->points[i].getVector3fMap() = cloud.points[i];
    if (cloud.hasNormals()) out->points[i].getNormalVector3fMap() = cloud.normals[i];
  }
  out->width = uint32_t(cloud.size());
  out->height = 1;
  return out;
}

// A PCL 4x4 float transform as a rigid pose, rotation re-orthonormalised.
inline Eigen::Isometry3d isometryFromPcl(const Eigen::Matrix4f& Mf) {
  const Eigen::Matrix4d M = Mf.cast<double>();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Quaterniond(Eigen::Matrix3d(M.topLeftCorner<3, 3>())).normalized().toRotationMatrix();
  T.translation() = M.topRightCorner<3, 1>();
  return T;
}

}  // namespace plantrec::detail
