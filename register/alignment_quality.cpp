#include "register/alignment_quality.hpp"

#include <Eigen/Eigenvalues>
#include <opencv2/imgproc.hpp>
#include <cmath>
#include <vector>

#include "capture/pixel_rays.hpp"
#include "register/voxel_hash_map.hpp"

namespace plantrec {

Eigen::Matrix<double, 6, 6> informationMatrix(const std::vector<Eigen::Vector3f>& q) {
  Eigen::Matrix<double, 6, 6> I = Eigen::Matrix<double, 6, 6>::Zero();
  for (const auto& pf : q) {
    const Eigen::Vector3d p = pf.cast<double>();
    Eigen::Matrix<double, 3, 6> G;
    G << 0, p.z(), -p.y(), 1, 0, 0,  //
        -p.z(), 0, p.x(), 0, 1, 0,   //
        p.y(), -p.x(), 0, 0, 0, 1;
    I.noalias() += G.transpose() * G;
  }
  return I;
}

double pointToPlaneStability(const std::vector<Eigen::Vector3f>& p, const std::vector<Eigen::Vector3f>& n) {
  if (p.size() < 6 || p.size() != n.size()) return -1;
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto& x : p) c += x.cast<double>();
  c /= double(p.size());
  double ss = 0;
  for (const auto& x : p) ss += (x.cast<double>() - c).squaredNorm();
  const double L = std::sqrt(ss / double(p.size()));
  if (!(L > 0)) return 0;
  Eigen::Matrix<double, 6, 6> C = Eigen::Matrix<double, 6, 6>::Zero();
  for (size_t i = 0; i < p.size(); ++i) {
    Eigen::Matrix<double, 6, 1> J;
    const Eigen::Vector3d ni = n[i].cast<double>();
    J << ((p[i].cast<double>() - c) / L).cross(ni), ni;
    C.noalias() += J * J.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> eig(C);
  const double lmax = eig.eigenvalues().maxCoeff();
  return lmax > 0 ? std::max(0.0, eig.eigenvalues().minCoeff()) / lmax : 0.0;
}

FreeSpaceTest::FreeSpaceTest(const TargetView& view, double margin) : view_(view), margin_(margin) {
  // "Near a measurement": within 5 pixels of a 512-pixel-wide image, scaled with the resolution.
  const int k = std::max(3, int(std::lround(11.0 * view.intrinsics.width / 512)) | 1);
  cv::dilate(view.depth > 0, near_measured_, cv::Mat::ones(k, k, CV_8U));
  // A point seen through only at its own pixel may sit on an edge that noise moved by a pixel
  // (the lateral edge noise is σ ≈ 1.6 px): the nearest depth of the 3x3 neighbourhood (scaled
  // with the resolution) decides. Invalid pixels count as infinitely far.
  const int e = std::max(3, int(std::lround(3.0 * view.intrinsics.width / 512)) | 1);
  cv::Mat far = view.depth.clone();
  far.setTo(UINT16_MAX, view.depth == 0);
  cv::erode(far, nearest_depth_, cv::Mat::ones(e, e, CV_8U));
  nearest_depth_.setTo(0, nearest_depth_ == UINT16_MAX);
}

std::vector<Eigen::Vector3f> rotatedNormals(const PointCloud& cloud, const Eigen::Isometry3f& T) {
  std::vector<Eigen::Vector3f> out;
  if (!cloud.hasNormals()) return out;
  out.reserve(cloud.size());
  for (const auto& n : cloud.normals) out.push_back(T.linear() * n);
  return out;
}

double FreeSpaceTest::violation(const std::vector<Eigen::Vector3f>& pts, const std::vector<Eigen::Vector3f>& normals) const {
  const CameraIntrinsics& K = view_.intrinsics;
  const bool facing = normals.size() == pts.size();
  const float min_cos = float(std::cos(kEdgeOnIncidenceDeg * M_PI / 180));
  size_t seen = 0, violated = 0;
  for (size_t i = 0; i < pts.size(); ++i) {
    const Eigen::Vector3f& p = pts[i];
    if (facing && std::abs(normals[i].dot(p)) < min_cos * p.norm()) continue;  // seen edge-on: cos θ = |n·p| / |p|
    const auto uv = K.project(p.cast<double>());
    if (!uv || !K.inImage(*uv)) continue;
    const int u = int(std::lround(uv->x())), v = int(std::lround(uv->y()));
    const uint16_t d = nearest_depth_.at<uint16_t>(v, u);
    if (d == 0 && near_measured_.at<uint8_t>(v, u)) continue;  // a dropout: says nothing
    ++seen;
    // The pixel's depth with the camera's range offset (along the point's ray p / p_z).
    const Eigen::Vector3d ray = p.cast<double>() / double(p.z());
    violated += d == 0 || rangeCorrectedDepth(d / view_.depth_scale, ray, view_.range_offset) > p.z() + margin_;
  }
  return seen ? double(violated) / double(seen) : -1.0;
}

namespace {
const char* doubtText(VerdictReason d) {
  switch (d) {
    case VerdictReason::LowInlierRatio: return "low inlier ratio over the overlap";
    case VerdictReason::SmallOverlap: return "small overlap";
    case VerdictReason::NormalsPartlyDisagree: return "surface orientations partly disagree";
    case VerdictReason::WeaklyConstrained: return "weakly constrained geometry";
    case VerdictReason::SomeFreeSpaceViolation: return "some free-space violation";
    default: return verdictReasonName(d);
  }
}
std::string doubtText(const std::vector<VerdictReason>& doubts) {
  std::string s;
  for (VerdictReason d : doubts) s += (s.empty() ? "" : "; ") + std::string(doubtText(d));
  return s;
}
}  // namespace

bool uncertainOnlyThroughNoise(const RegistrationResult& r) {
  if (r.verdict != Verdict::Uncertain) return false;
  for (VerdictReason d : r.doubts)
    if (d != VerdictReason::LowInlierRatio && d != VerdictReason::NormalsPartlyDisagree) return false;
  return true;
}

namespace {

// The share of the target's points with a moved source point within `distance`. A view that saw
// more than the other (a bench within range of one camera only) overlaps it by little of its
// own cloud, while the other lies wholly in the overlap: the overlap is the larger share
// (measured: a right daylight-greenhouse pair 30° apart, 0.09° / 2.6 mm off, 75k source points
// against 7.6k: shares 0.09 and 0.79 — called a small overlap, it broke the odometry there).
double targetShareNear(const std::vector<Eigen::Vector3f>& moved_source, const PointCloud& target, double distance) {
  if (target.empty()) return 0;
  const VoxelHashMap near(moved_source, distance, target.size());
  size_t n = 0;
  for (const auto& q : target.points) n += near.hasNeighbour(q);
  return double(n) / double(target.size());
}

// The figures that need the correspondences: inliers, overlap, RMSE, normal agreement, the
// information matrix and stability.
// `moved` is the source at r.T_target_source.
void measureCorrespondences(const PointCloud& source, const std::vector<Eigen::Vector3f>& moved, const PointCloud& target,
                            const QualityOptions& o, RegistrationResult& r) {
  const VoxelHashMap map(target.points, o.overlap_distance);
  const Eigen::Matrix3f R = r.T_target_source.linear().cast<float>();
  const bool normals = source.hasNormals() && target.hasNormals();
  const double cos_agree = std::cos(o.normal_agreement_deg * M_PI / 180);
  size_t in_overlap = 0, agree = 0;
  double se = 0;
  std::vector<Eigen::Vector3f> inlier_targets, inlier_normals;
  for (size_t i = 0; i < source.size(); ++i) {
    float d2 = 0;
    const int j = map.nearest(moved[i], &d2);
    if (j < 0) continue;
    ++in_overlap;
    if (d2 > o.inlier_distance * o.inlier_distance) continue;
    ++r.inliers;
    se += d2;
    inlier_targets.push_back(target.points[size_t(j)]);
    if (target.hasNormals()) inlier_normals.push_back(target.normals[size_t(j)]);
    // Unoriented: a leaf seen from its two sides has opposite camera-facing normals.
    if (normals && std::abs((R * source.normals[i]).dot(target.normals[size_t(j)])) > cos_agree) ++agree;
  }
  r.overlap = std::max(double(in_overlap) / double(source.size()), targetShareNear(moved, target, o.overlap_distance));
  r.inlier_ratio = in_overlap ? double(r.inliers) / double(in_overlap) : 0.0;
  r.inlier_rmse = r.inliers ? std::sqrt(se / double(r.inliers)) : 0.0;
  r.normal_agreement = !normals ? 1.0 : r.inliers ? double(agree) / double(r.inliers) : 0.0;  // 1: not measurable
  r.information = informationMatrix(inlier_targets);
  r.stability = target.hasNormals() ? pointToPlaneStability(inlier_targets, inlier_normals) : -1;
}

double freeSpaceViolation(const std::vector<Eigen::Vector3f>& moved, const std::vector<Eigen::Vector3f>& moved_normals,
                          const QualityOptions& o, const TargetView* view, const FreeSpaceTest* free_space) {
  if (!view || view->depth.empty()) return -1;
  return free_space ? free_space->violation(moved, moved_normals)
                    : FreeSpaceTest(*view, o.free_space_margin).violation(moved, moved_normals);
}

void setVerdict(RegistrationResult& r, Verdict v, VerdictReason cause, const std::string& why) {
  r.verdict = v;
  r.cause = cause;
  r.reason = why;
}

// The verdict from the figures: failed at the first hard limit missed, else uncertain with every
// doubt raised (a low inlier ratio may hide a free-space violation), else ok.
void judge(const QualityOptions& o, RegistrationResult& r) {
  // Degenerate geometry (a plane, a line) leaves directions of the pose unconstrained.
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> eig(r.information);
  const double lmin = eig.eigenvalues().minCoeff(), lmax = eig.eigenvalues().maxCoeff();
  using VR = VerdictReason;
  const Verdict F = Verdict::Failed;
  if (r.inliers < o.min_inliers) return setVerdict(r, F, VR::TooFewInliers, "too few inliers (" + std::to_string(r.inliers) + ")");
  if (r.overlap < o.min_overlap) return setVerdict(r, F, VR::BarelyOverlap, "the clouds barely overlap");
  if (r.inlier_ratio < o.min_inlier_ratio) return setVerdict(r, F, VR::FewPointsCoincide, "few points of the overlap coincide");
  if (r.normal_agreement < o.min_normal_agreement) return setVerdict(r, F, VR::NormalsDisagree, "surface orientations disagree");
  if (!(lmax > 0) || lmin < o.degenerate_eigen_ratio * lmax)
    return setVerdict(r, F, VR::Degenerate, "degenerate geometry: the pose is not constrained");
  if (r.free_space_violation > o.max_free_space)
    return setVerdict(r, F, VR::SeenThrough, "the target camera saw through the moved source (free-space violation)");
  auto doubt = [&](bool raised, VerdictReason why) {
    if (raised) r.doubts.push_back(why);
  };
  doubt(r.inlier_ratio < o.ok_inlier_ratio, VR::LowInlierRatio);
  doubt(r.overlap < o.ok_overlap, VR::SmallOverlap);
  doubt(r.normal_agreement < o.ok_normal_agreement, VR::NormalsPartlyDisagree);
  doubt(lmin < o.weak_eigen_ratio * lmax, VR::WeaklyConstrained);
  doubt(r.free_space_violation > o.ok_free_space, VR::SomeFreeSpaceViolation);
  if (!r.doubts.empty()) return setVerdict(r, Verdict::Uncertain, r.doubts.front(), doubtText(r.doubts));
  setVerdict(r, Verdict::Ok, VR::None, "");
}

}  // namespace

void assessAlignment(const PointCloud& source, const PointCloud& target, const QualityOptions& o, RegistrationResult& r,
                     const TargetView* view, const FreeSpaceTest* free_space) {
  r.inliers = 0;
  r.doubts.clear();
  r.inlier_ratio = r.overlap = r.inlier_rmse = r.normal_agreement = 0;
  r.information.setZero();
  if (source.size() < o.min_inliers || target.size() < o.min_inliers)
    return setVerdict(r, Verdict::Failed, VerdictReason::TooFewPoints, "too few points to register");
  const Eigen::Isometry3f T = r.T_target_source.cast<float>();
  std::vector<Eigen::Vector3f> moved(source.size());  // the source where the pose puts it, for every figure
  for (size_t i = 0; i < source.size(); ++i) moved[i] = T * source.points[i];
  measureCorrespondences(source, moved, target, o, r);
  r.free_space_violation = freeSpaceViolation(moved, rotatedNormals(source, T), o, view, free_space);
  judge(o, r);
}

}  // namespace plantrec
