#include "capture/trajectory.hpp"
#include "capture/input_error.hpp"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include "capture/atomic_file.hpp"

namespace plantrec {
namespace {

// Reads the next number with strtod, which (unlike istream) accepts "nan" and "inf", so that
// such values are reported as what they are instead of as a syntax error.
bool readNumber(std::istringstream& in, double& out) {
  std::string token;
  if (!(in >> token)) return false;
  char* end = nullptr;
  out = std::strtod(token.c_str(), &end);
  return end && *end == '\0';
}

}  // namespace

Eigen::Isometry3d rigidFromMatrix(const Eigen::Matrix4d& M, const std::string& what) {
  if (!M.allFinite()) throw std::invalid_argument(what + ": pose contains NaN or infinity");
  if ((M.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > 1e-6)
    throw std::invalid_argument(what + ": last row of the 4x4 pose is not 0 0 0 1");
  const Eigen::Matrix3d R = M.topLeftCorner<3, 3>();
  const double ortho = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (ortho > 1e-3 || std::abs(R.determinant() - 1.0) > 1e-3)
    throw std::invalid_argument(what + ": rotation block is not a rotation (R^T R != I or det != 1)");
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  // Re-orthonormalise so that accumulated products stay rigid.
  T.linear() = Eigen::Quaterniond(R).normalized().toRotationMatrix();
  T.translation() = M.topRightCorner<3, 1>();
  return T;
}

std::vector<Eigen::Isometry3d> readRedwoodLog(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path.string() + ": cannot open trajectory");
  std::vector<Eigen::Isometry3d> poses;
  std::string line;
  int line_no = 0;
  auto nextLine = [&]() -> bool {
    while (std::getline(in, line)) {
      ++line_no;
      if (line.find_first_not_of(" \t\r") != std::string::npos) return true;
    }
    return false;
  };
  while (nextLine()) {
    std::istringstream head(line);
    long a, b, c;
    if (!(head >> a >> b >> c))
      throw InputError(path.string() + ":" + std::to_string(line_no) +
                               ": expected a header line 'i j k'");
    Eigen::Matrix4d M;
    for (int r = 0; r < 4; ++r) {
      if (!nextLine())
        throw InputError(path.string() + ": pose " + std::to_string(poses.size()) +
                                 " is cut off (fewer than 4 matrix rows)");
      std::istringstream row(line);
      for (int col = 0; col < 4; ++col)
        if (!readNumber(row, M(r, col)))
          throw InputError(path.string() + ":" + std::to_string(line_no) +
                                   ": expected 4 numbers in a matrix row");
    }
    poses.push_back(rigidFromMatrix(M, path.string() + " pose " + std::to_string(poses.size())));
  }
  return poses;
}

void writeRedwoodLog(const std::filesystem::path& path, const std::vector<Eigen::Isometry3d>& T) {
  writeFileAtomic(path, [&](std::ostream& out) {
    out << std::setprecision(12);
    for (size_t i = 0; i < T.size(); ++i) {
      out << i << ' ' << i << ' ' << i + 1 << '\n';
      const Eigen::Matrix4d M = T[i].matrix();
      for (int r = 0; r < 4; ++r)
        out << M(r, 0) << ' ' << M(r, 1) << ' ' << M(r, 2) << ' ' << M(r, 3) << '\n';
    }
  });
}

std::vector<std::pair<double, Eigen::Isometry3d>> readTumTrajectory(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path.string() + ": cannot open trajectory");
  std::vector<std::pair<double, Eigen::Isometry3d>> out;
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty() || line[0] == '#' || line.find_first_not_of(" \t\r") == std::string::npos) continue;
    std::istringstream ss(line);
    double t, tx, ty, tz, qx, qy, qz, qw;
    const std::string where = path.string() + ":" + std::to_string(line_no);
    bool ok = true;
    for (double* v : {&t, &tx, &ty, &tz, &qx, &qy, &qz, &qw}) ok = ok && readNumber(ss, *v);
    if (!ok)
      throw InputError(where + ": expected 'timestamp tx ty tz qx qy qz qw'");
    Eigen::Quaterniond q(qw, qx, qy, qz);
    const double n = q.norm();
    if (!std::isfinite(n) || !std::isfinite(tx + ty + tz + t) || std::abs(n - 1.0) > 1e-2)
      throw InputError(where + ": pose is not finite or its quaternion is not unit length");
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = q.normalized().toRotationMatrix();
    T.translation() = Eigen::Vector3d(tx, ty, tz);
    out.emplace_back(t, T);
  }
  return out;
}

}  // namespace plantrec
