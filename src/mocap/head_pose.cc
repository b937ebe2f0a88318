#include "facies/mocap/head_pose.h"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>

#include "facies/core/check.h"

namespace facies {
namespace {

// Kabsch over the listed markers; ok is false when they do not fix a rotation.
HeadPoseFit Kabsch(const std::vector<Eigen::Vector3d>& model,
                   const std::vector<Eigen::Vector3d>& measured, const std::vector<int>& use) {
  HeadPoseFit fit;
  fit.used = static_cast<int>(use.size());
  if (use.size() < 3) return fit;
  Eigen::Vector3d cm = Eigen::Vector3d::Zero(), cx = Eigen::Vector3d::Zero();
  for (int i : use) cm += model[i], cx += measured[i];
  cm /= use.size();
  cx /= use.size();
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  double spread = 0.0;
  for (int i : use) {
    covariance += (measured[i] - cx) * (model[i] - cm).transpose();
    spread += (model[i] - cm).squaredNorm();
  }
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(covariance,
                                              Eigen::ComputeFullU | Eigen::ComputeFullV);
  // Collinear markers leave a rotation about their line free.
  if (!(svd.singularValues()(1) > 1e-9 * spread)) return fit;
  Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
  if ((svd.matrixU() * svd.matrixV().transpose()).determinant() < 0) d(2, 2) = -1.0;
  fit.pose.rotation = svd.matrixU() * d * svd.matrixV().transpose();
  fit.pose.translation = cx - fit.pose.rotation * cm;
  double sum = 0.0;
  for (int i : use) sum += (fit.pose.Apply(model[i]) - measured[i]).squaredNorm();
  fit.rms = std::sqrt(sum / use.size());
  fit.ok = true;
  return fit;
}

}  // namespace

HeadPoseFit FitHeadPose(const std::vector<Eigen::Vector3d>& model,
                        const std::vector<Eigen::Vector3d>& measured, double outlier) {
  FACIES_CHECK(model.size() == measured.size());
  std::vector<int> use;
  for (size_t i = 0; i < measured.size(); ++i) {
    if (measured[i].allFinite() && model[i].allFinite()) use.push_back(static_cast<int>(i));
  }
  HeadPoseFit fit = Kabsch(model, measured, use);
  if (!fit.ok || use.size() < 4) return fit;
  std::vector<double> residual;
  for (int i : use) residual.push_back((fit.pose.Apply(model[i]) - measured[i]).norm());
  std::vector<double> sorted = residual;
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  const double median = sorted[sorted.size() / 2];
  const size_t worst = std::max_element(residual.begin(), residual.end()) - residual.begin();
  if (residual[worst] <= outlier || residual[worst] <= 3.0 * median) return fit;
  const int rejected = use[worst];
  use.erase(use.begin() + worst);
  HeadPoseFit refit = Kabsch(model, measured, use);
  if (!refit.ok) return fit;
  refit.rejected = rejected;
  return refit;
}

}  // namespace facies
