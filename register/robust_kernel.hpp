// The one robust kernel of the point-to-plane refinement: Geman–McClure, ρ(r) = r² / (σ² + r²)
// (Geman & McClure 1987; the kernel Zhou, Park, Koltun 2016 (FGR) and Open3D's robust ICP use).
// Iteratively reweighted least squares minimises Σ ρ(r) with the weight w(r) = ρ'(r) / (2r) =
// σ⁴ / (σ² + r²)² — up to the constant σ², the square of σ² / (σ² + r²). Internal to register/.
#pragma once

namespace plantrec {

struct GemanMcClure {
  explicit GemanMcClure(double sigma) : sigma2(sigma * sigma) {}
  double rho(double r) const { return r * r / (sigma2 + r * r); }
  double weight(double r) const {
    const double a = sigma2 / (sigma2 + r * r);
    return a * a;
  }
  double sigma2;
};

}  // namespace plantrec
