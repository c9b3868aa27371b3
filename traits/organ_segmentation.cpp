#include "traits/organ_segmentation.hpp"

#include <algorithm>
#include <Eigen/Eigenvalues>
#include <cmath>

#include "capture/median.hpp"
#include "capture/preprocess.hpp"
#include "traits/leaf_measurement.hpp"
#include "traits/leaf_split.hpp"

namespace plantrec {
namespace {

constexpr size_t kMinStemSlicePoints = 8;
constexpr double kStemPercentile = 0.8;
constexpr double kAboveReference = 0.005;  // m: points this close above the soil are soil
constexpr size_t kStemBaseSlices = 3;      // slices that establish the stem and its width
constexpr double kNarrowSearch = 2.0;      // stem radii: the search once the stem is established ...
constexpr double kNarrowMargin = 0.005;    // ... plus this, m
constexpr double kMaxStemHeight = 5.0;
constexpr double kMinRoundness = 0.15;     // a slice flatter than this is a blade, not the stem
constexpr int kFlatSlicesToStop = 2;     // m: the trace stops here at the latest
constexpr double kRimBand = 0.015;         // m inside the pot's radius: the rim above the soil

double percentile(std::vector<double> v, double q) {
  const size_t k = std::min(v.size() - 1, size_t(q * double(v.size())));
  std::nth_element(v.begin(), v.begin() + long(k), v.end());
  return v[k];
}

// λ_min / λ_max of the slice points' horizontal scatter about their centre: ~1 for a ring, ~0 for
// a line.
double roundness(const std::vector<double>& x, const std::vector<double>& y, const Eigen::Vector2d& c) {
  Eigen::Matrix2d S = Eigen::Matrix2d::Zero();
  for (size_t k = 0; k < x.size(); ++k) {
    const Eigen::Vector2d d(x[k] - c.x(), y[k] - c.y());
    S += d * d.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(S);
  return es.eigenvalues()[1] > 0 ? es.eigenvalues()[0] / es.eigenvalues()[1] : 0;
}

// The stem from the soil up: each slice's points near the centre below it; their median is the
// next centre. The first kStemBaseSlices must stay within stem_max_radius of it (a stem, not a
// leaf lying on the soil) and give the stem's width, to which the search narrows from the first
// slice on (a pepper's 8 mm stem has leaves within the first search's 4 cm); the trace goes on
// through the whorl where the leaves leave it, as long as a slice has points there.
StemLine traceStem(const PointCloud& c, const SoilReference& ref, const OrganOptions& o) {
  StemLine s;
  Eigen::Vector2d centre = ref.axis;
  std::vector<double> radii;
  double search = o.stem_search;
  int flat = 0;
  for (double z0 = ref.z + kAboveReference; z0 < ref.z + kMaxStemHeight; z0 += o.stem_slice) {
    std::vector<double> x, y;
    for (const auto& p : c.points)
      if (p.z() >= z0 && p.z() < z0 + o.stem_slice && (p.head<2>().cast<double>() - centre).norm() < search)
        x.push_back(p.x()), y.push_back(p.y());
    if (x.size() < kMinStemSlicePoints) break;
    const Eigen::Vector2d next(median(x), median(y));
    std::vector<double> r;
    for (size_t k = 0; k < x.size(); ++k) r.push_back((Eigen::Vector2d(x[k], y[k]) - next).norm());
    if (radii.size() < kStemBaseSlices && percentile(r, kStemPercentile) > o.stem_max_radius) break;
    // A stem's slice surrounds its centre; a blade's (a leaf rising out of the whorl that the
    // trace would follow) is a line across it: two such slices in a row end the stem.
    flat = roundness(x, y, next) < kMinRoundness ? flat + 1 : 0;
    if (flat == kFlatSlicesToStop) {
      s.centres.pop_back();
      s.top_z -= o.stem_slice;
      break;
    }
    centre = next;
    s.centres.emplace_back(centre.x(), centre.y(), z0 + 0.5 * o.stem_slice);
    if (radii.size() < kStemBaseSlices) {
      radii.push_back(median(r));
      search = std::min(o.stem_search, kNarrowSearch * median(radii) + kNarrowMargin);
    }
    s.top_z = z0 + o.stem_slice;
  }
  if (!radii.empty()) s.radius = median(radii);
  return s;
}

}  // namespace

const char* organName(Organ o) {
  switch (o) {
    case Organ::Pot: return "pot";
    case Organ::Stem: return "stem";
    case Organ::Leaf: return "leaf";
    case Organ::Other: return "other";
  }
  return "?";
}

Eigen::Vector3d StemLine::at(double z) const {
  if (centres.empty()) return Eigen::Vector3d(0, 0, z);
  size_t best = 0;
  for (size_t k = 1; k < centres.size(); ++k)
    if (std::abs(centres[k].z() - z) < std::abs(centres[best].z() - z)) best = k;
  return centres[best];
}

OrganLabels segmentOrgans(const PointCloud& c, const SoilReference& ref, const OrganOptions& o) {
  OrganLabels out;
  out.organ.assign(c.size(), Organ::Other);
  out.leaf.assign(c.size(), -1);
  out.stem = traceStem(c, ref, o);
  const double cut = std::max(o.min_stem_cut, o.stem_cut_factor * out.stem.radius);
  std::vector<size_t> rest;
  for (size_t i = 0; i < c.size(); ++i) {
    const Eigen::Vector3f& p = c.points[i];
    const bool rim = ref.pot_rim_z && p.z() <= *ref.pot_rim_z + kAboveReference &&
                     (p.head<2>().cast<double>() - ref.axis).norm() > *ref.pot_radius - kRimBand;
    if (p.z() <= ref.z + kAboveReference || rim) {
      out.organ[i] = Organ::Pot;
    } else if (!out.stem.centres.empty() && p.z() <= out.stem.top_z &&
               (p.head<2>().cast<double>() - out.stem.at(p.z()).head<2>()).norm() < cut) {
      out.organ[i] = Organ::Stem;
    } else {
      rest.push_back(i);
    }
  }
  const PointCloud free = c.select(rest);
  for (const auto& cluster : voxelClusters(free, o.leaf_gap, int(o.min_leaf_points))) {
    std::vector<size_t> idx;
    for (size_t k : cluster) idx.push_back(rest[k]);
    const PointCloud piece = c.select(idx);
    for (const auto& part : splitIntoLeaves(piece, out.stem, o.min_leaf_length, o.min_leaf_points, o.split)) {
      const LeafMeasurement leaf = measureLeaf(piece.select(part), out.stem, cut, ref.z);
      if (part.size() < o.min_leaf_points || bladeLength(leaf) < o.min_leaf_length) continue;  // a fragment
      for (size_t k : part) out.organ[idx[k]] = Organ::Leaf, out.leaf[idx[k]] = int(out.leaves.size());
      out.leaves.push_back(leaf);
    }
  }
  // A plant most of whose leaves start narrow or beyond the stem's cut holds them on petioles: a
  // broadleaf's, whose thin petioles the fused model shows narrow or lost. On a grass the few
  // leaves that look so are blades half hidden where they leave the stem (sugarcane, 24 views:
  // 2 of 10 leaves "on 26 mm petioles", their lengths -9 and -13 %).
  const auto petiolate = std::count_if(out.leaves.begin(), out.leaves.end(), looksPetiolate);
  if (2 * size_t(petiolate) > out.leaves.size())
    for (auto& l : out.leaves) takePetiole(l);
  return out;
}

}  // namespace plantrec
