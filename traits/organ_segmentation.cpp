#include "traits/organ_segmentation.hpp"

#include <algorithm>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <optional>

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
constexpr int kFlatSlicesToStop = 2;
// Above its base a stem goes on along its line; a leaf rising out of the whorl (a sugarcane's or
// maize's upper leaves, rolled: a slice of it is as round as the stem's) leads the trace off it.
// A slice whose centre steps off the base's lean by more than kMaxStemStepDeg is taken on the
// line instead (a leaf base beside the stem pulls the median aside), and kOffLineSlices such
// slices in a row end the stem where they began; so do kOffLineSlices centres in a row each
// beyond the stem's radius from the line through the centres so far and farther than the one
// before (a steep leaf followed). Without these rules the trace ran up a leaf rising at 45° from
// the whorl (sugarcane seed 1, 24 views: to 0.985 m, 8 of 9 leaves matched; maize seed 1: 4 of 8).
// Checked on plants outside the traits bench (sugarcane, maize, sorghum seeds 4 and 5, 24 views):
// leaf count exact 2 -> 5 of 6, leaves matched 51 -> 57 of 57; the leaves above where the stem
// now ends take its last centimetres (total leaf area +2..16 % -> +2..17 %).
constexpr double kMaxStemStepDeg = 30;
constexpr int kOffLineSlices = 3;
// Where the trace stopped, the stalk may go on inside the whorl (its sheaths and the leaf bases
// round it jolt the centre off the line): the stem is carried on up its line while a slice's
// points at the stalk's surface (kSurfaceBand stem radii from the line) lie all round it, in at
// least kMinRoundSectors of kRoundSectors directions; a leaf beside the line fills a few.
constexpr double kSurfaceBandLow = 0.5, kSurfaceBandHigh = 1.5;
constexpr int kRoundSectors = 8, kMinRoundSectors = 7;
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

// The base slices' lean: their horizontal step per slice.
Eigen::Vector2d baseLean(const std::vector<Eigen::Vector3d>& c) {
  return (c[kStemBaseSlices - 1] - c[0]).head<2>() / double(kStemBaseSlices - 1);
}

// How far `p` (at height z) lies horizontally from the least-squares line x(z), y(z) of `c`.
double offLine(const std::vector<Eigen::Vector3d>& c, const Eigen::Vector2d& p, double z) {
  double mz = 0;
  Eigen::Vector2d m = Eigen::Vector2d::Zero();
  for (const auto& q : c) mz += q.z() / double(c.size()), m += q.head<2>() / double(c.size());
  double vz = 0;
  Eigen::Vector2d cov = Eigen::Vector2d::Zero();
  for (const auto& q : c) vz += (q.z() - mz) * (q.z() - mz), cov += (q.z() - mz) * (q.head<2>() - m);
  const Eigen::Vector2d slope = vz > 0 ? Eigen::Vector2d(cov / vz) : Eigen::Vector2d::Zero();
  return (p - m - (z - mz) * slope).norm();
}

// Whether the trace is still on the stem's line above its base (the rules at kMaxStemStepDeg):
// fed each slice's centre, it says where to take it and where the stem ended.
struct StemLineWatch {
  size_t held = 0, held_from = 0;   // slices in a row taken on the line, from this centre on
  size_t grown = 0, grown_from = 0; // slices in a row farther off the line than the one before
  double last_off = 0;
  std::optional<size_t> end;        // the stem's centres end here (exclusive)

  // The centre to take for `next` at height z, given the centres so far and the stem's radius.
  Eigen::Vector2d take(const std::vector<Eigen::Vector3d>& c, const Eigen::Vector2d& next, double z, double slice, double radius) {
    if (c.size() <= kStemBaseSlices) return next;
    const Eigen::Vector2d on_line = c.back().head<2>() + baseLean(c);
    const bool off_step = (next - on_line).norm() > slice * std::tan(kMaxStemStepDeg * M_PI / 180);
    const double off = off_step ? 0.0 : offLine(c, next, z);
    if (off_step && held++ == 0) held_from = c.size();
    if (!off_step) held = 0;
    if (!off_step && off > last_off && grown++ == 0) grown_from = c.size();
    if (off_step || off <= last_off) grown = 0;
    last_off = off;
    if (held == size_t(kOffLineSlices)) end = held_from;
    if (grown >= size_t(kOffLineSlices) && off > radius) end = grown_from;  // a steep leaf followed
    return off_step ? on_line : next;
  }
  // Where the stem's centres end once the trace has stopped: slices taken on the line at its
  // top were never seen as stem.
  size_t endOf(size_t centres) const { return end ? *end : (held > 0 ? held_from : centres); }
};

// Whether the slice [z0, z0 + slice) has points all round `centre` at the stalk's surface.
bool roundAt(const PointCloud& c, const Eigen::Vector2d& centre, double z0, double slice, double radius) {
  std::vector<bool> hit(kRoundSectors, false);
  for (const auto& p : c.points) {
    if (p.z() < z0 || p.z() >= z0 + slice) continue;
    const Eigen::Vector2d d = p.head<2>().cast<double>() - centre;
    if (d.norm() < kSurfaceBandLow * radius || d.norm() > kSurfaceBandHigh * radius) continue;
    const double a = std::atan2(d.y(), d.x()) + M_PI;  // [0, 2π]
    hit[size_t(std::min(kRoundSectors - 1, int(a / (2 * M_PI) * kRoundSectors)))] = true;
  }
  return std::count(hit.begin(), hit.end(), true) >= kMinRoundSectors;
}

// The stem carried on up its line from its traced top, below `max_z`, while the stalk is seen
// round it.
void extendThroughWhorl(const PointCloud& c, const OrganOptions& o, double max_z, StemLine& s) {
  if (s.centres.size() <= kStemBaseSlices || !(s.radius > 0)) return;
  const Eigen::Vector2d lean = baseLean(s.centres);
  for (;;) {
    const Eigen::Vector2d centre = s.centres.back().head<2>() + lean;
    const double z0 = s.centres.back().z() + 0.5 * o.stem_slice;
    if (z0 >= max_z || !roundAt(c, centre, z0, o.stem_slice, s.radius)) break;
    s.centres.emplace_back(centre.x(), centre.y(), z0 + 0.5 * o.stem_slice);
  }
}

// The stem from the soil up: each slice's points near the centre below it; their median is the
// next centre. The first kStemBaseSlices must stay within stem_max_radius of it (a stem, not a
// leaf lying on the soil) and give the stem's width, to which the search narrows from the first
// slice on (a pepper's 8 mm stem has leaves within the first search's 4 cm); the trace goes on
// through the whorl where the leaves leave it, as long as a slice has points there, is not a
// blade's (flat) and stays on the stem's line (StemLineWatch).
StemLine traceStem(const PointCloud& c, const SoilReference& ref, const OrganOptions& o) {
  StemLine s;
  Eigen::Vector2d centre = ref.axis;
  std::vector<double> radii;
  double search = o.stem_search;
  int flat = 0;
  StemLineWatch line;
  for (double z0 = ref.z + kAboveReference; z0 < ref.z + kMaxStemHeight && !line.end; z0 += o.stem_slice) {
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
      break;
    }
    centre = line.take(s.centres, next, z0 + 0.5 * o.stem_slice, o.stem_slice, s.radius);
    s.centres.emplace_back(centre.x(), centre.y(), z0 + 0.5 * o.stem_slice);
    if (radii.size() < kStemBaseSlices) {
      radii.push_back(median(r));
      search = std::min(o.stem_search, kNarrowSearch * median(radii) + kNarrowMargin);
      s.radius = median(radii);
    }
  }
  s.centres.resize(std::min(s.centres.size(), line.endOf(s.centres.size())));
  extendThroughWhorl(c, o, ref.z + kMaxStemHeight, s);
  if (!s.centres.empty()) s.top_z = s.centres.back().z() + 0.5 * o.stem_slice;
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
