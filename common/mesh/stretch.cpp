#include "mesh/stretch.hpp"

#include <Eigen/Eigenvalues>

#include <cmath>
#include <cstdio>
#include <sstream>

#include "util/error.hpp"
#include "util/random.hpp"

namespace rfcorr::mesh {

Eigen::Matrix3d principal_axes(const Vertices& V) {
  if (V.rows() == 0) return Eigen::Matrix3d::Identity();
  const Eigen::RowVector3d centroid = V.colwise().mean();
  const Eigen::MatrixXd X = V.rowwise() - centroid;
  const Eigen::Matrix3d covariance = X.transpose() * X / double(V.rows());
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(covariance);
  Eigen::Matrix3d axes;
  for (int i = 0; i < 3; ++i) axes.col(i) = eig.eigenvectors().col(2 - i);  // decreasing spread
  if (axes.determinant() < 0) axes.col(2) = -axes.col(2);
  return axes;
}

void stretch_along_principal_axes(Vertices& V, const std::array<double, 3>& factors) {
  if (V.rows() == 0) return;
  const Eigen::Matrix3d axes = principal_axes(V);
  const Eigen::RowVector3d centroid = V.colwise().mean();
  const Eigen::Matrix3d S = axes * Eigen::Vector3d(factors[0], factors[1], factors[2]).asDiagonal() * axes.transpose();
  V = ((V.rowwise() - centroid) * S).rowwise() + centroid;  // S is symmetric
}

std::array<double, 3> stretch_factors(std::uint64_t seed, const std::string& name, int copy, double max_girth,
                                      double max_length) {
  std::uint64_t h = 0xcbf29ce484222325ULL;  // FNV-1a of the name
  for (unsigned char c : name) h = (h ^ c) * 0x100000001b3ULL;
  util::SplitMix64 rng(util::derive_seed(util::derive_seed(seed, h), std::uint64_t(copy)));
  auto draw = [&](double max) { return std::exp((2 * rng.uniform01() - 1) * std::log(std::max(1.0, max))); };
  const double length = draw(max_length), girth = draw(max_girth);
  std::array<double, 3> f = {length, girth * draw(1.05), girth * draw(1.05)};
  for (double& x : f) x = std::round(x * 1000) / 1000;  // what format_stretch passes on: the plan and a direct call agree
  return f;
}

std::array<double, 3> parse_stretch(const std::string& text, const std::string& what) {
  std::array<double, 3> f{};
  std::stringstream in(text);
  std::string item;
  int n = 0;
  while (std::getline(in, item, ',')) {
    size_t used = 0;
    double x = 0;
    try {
      x = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (n >= 3 || used != item.size() || !std::isfinite(x) || x <= 0)
      throw UsageError(what + " '" + text + "': expected three positive numbers, e.g. 1.1,0.9,1");
    f[size_t(n++)] = x;
  }
  if (n != 3) throw UsageError(what + " '" + text + "': expected three positive numbers, e.g. 1.1,0.9,1");
  return f;
}

std::string format_stretch(const std::array<double, 3>& f) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.3f,%.3f,%.3f", f[0], f[1], f[2]);
  return buffer;
}

}  // namespace rfcorr::mesh
