// The baseline: PCL's point-to-point ICP on the full clouds from the identity (or the guess).
#include <pcl/registration/icp.h>

#include <pcl/console/print.h>

#include "capture/pcl_bridge.hpp"
#include "register/registration_methods.hpp"
#include "capture/stage_clock.hpp"

namespace plantrec {

using detail::isometryFromPcl;
using detail::toPclXYZ;

Eigen::Isometry3d pclIcp(const PointCloud& source, const PointCloud& target, const Eigen::Isometry3d& init, int& iterations) {
  // PCL prints "not enough correspondences" to the console; the verdict reports it instead.
  pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
  pcl::IterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ> icp;
  icp.setInputSource(toPclXYZ(source));
  icp.setInputTarget(toPclXYZ(target));
  icp.setMaximumIterations(kBaselineIcpIterations);
  icp.setMaxCorrespondenceDistance(kBaselineIcpDistance);
  icp.setTransformationEpsilon(1e-8);
  icp.setEuclideanFitnessEpsilon(1e-8);
  pcl::PointCloud<pcl::PointXYZ> aligned;
  icp.align(aligned, init.matrix().cast<float>());
  iterations += icp.nr_iterations_;
  return isometryFromPcl(icp.getFinalTransformation());
}

RegistrationResult registerPlainIcp(const PointCloud& source, const PointCloud& target, const RegistrationOptions& o,
                                    const RegistrationInputs& in) {
  RegistrationResult r;
  StageClock clock(r.times);
  r.T_target_source = pclIcp(source, target, in.initial_guess.value_or(Eigen::Isometry3d::Identity()), r.iterations);
  r.hypothesis = in.initial_guess ? HypothesisSource::InitialGuess : HypothesisSource::Identity;
  clock.lap("icp");
  assessOnFineGrid(source, target, o, in, r);
  clock.lap("assessment");
  return r;
}

}  // namespace plantrec
