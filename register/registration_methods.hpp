// The three methods behind registerPair, and what the baselines share. Internal to register/:
// callers go through registerPair, which checks the inputs first.
#pragma once

#include "register/registration.hpp"

namespace plantrec {

RegistrationResult registerGncIcp(const PointCloud& source, const PointCloud& target, const RegistrationOptions& o,
                                  const RegistrationInputs& in);
RegistrationResult registerPlainIcp(const PointCloud& source, const PointCloud& target, const RegistrationOptions& o,
                                    const RegistrationInputs& in);
RegistrationResult registerPaper(const PointCloud& source, const PointCloud& target, const RegistrationOptions& o,
                                 const RegistrationInputs& in);

// PCL point-to-point ICP with the settings both baselines use (the paper states none):
// kBaselineIcpIterations, kBaselineIcpDistance.
constexpr int kBaselineIcpIterations = 50;
constexpr double kBaselineIcpDistance = 0.05;  // m
Eigen::Isometry3d pclIcp(const PointCloud& source, const PointCloud& target, const Eigen::Isometry3d& init, int& iterations);

// A cloud on a grid with normals: those the cloud brings (preprocessing estimates them at full
// resolution) averaged per voxel by the downsampling, PCA normals only where it brings none.
// Suite: orbit pairs 90° apart register 100 % with the averaged normals, 80 % with PCA normals
// on the 1 cm grid.
PointCloud onGrid(const PointCloud& cloud, double grid, const GncIcpSettings& s);

// Assesses `r.T_target_source` on clouds downsampled to the fine grid, with PCA normals (the
// baselines' assessment; gnc-icp assesses on onGrid's).
void assessOnFineGrid(const PointCloud& source, const PointCloud& target, const RegistrationOptions& o,
                      const RegistrationInputs& in, RegistrationResult& r);

}  // namespace plantrec
