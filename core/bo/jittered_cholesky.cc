#include "core/bo/jittered_cholesky.h"

namespace btrl::bo {
namespace {

constexpr double kMinPivotFraction = 1e-12;
constexpr double kFirstJitterFraction = 1e-10;  // two decades above the pivot floor
constexpr double kMaxJitterFraction = 1e-2;

bool Acceptable(const Eigen::LLT<Eigen::MatrixXd>& llt, double min_pivot) {
  return llt.info() == Eigen::Success &&
         llt.matrixLLT().diagonal().array().square().minCoeff() >= min_pivot;
}

}  // namespace

double MinCholeskyPivot(double scale) { return kMinPivotFraction * scale; }

JitteredCholeskyResult JitteredCholesky(const Eigen::MatrixXd& K, double scale,
                                        Eigen::LLT<Eigen::MatrixXd>* llt) {
  JitteredCholeskyResult r;
  const double min_pivot = MinCholeskyPivot(scale);
  llt->compute(K);
  ++r.attempts;
  if (Acceptable(*llt, min_pivot)) {
    r.ok = true;
    return r;
  }
  Eigen::MatrixXd Kj(K.rows(), K.cols());
  for (double jitter = kFirstJitterFraction * scale; jitter <= kMaxJitterFraction * scale * (1 + 1e-9);
       jitter *= 10) {
    Kj = K;
    Kj.diagonal().array() += jitter;
    llt->compute(Kj);
    ++r.attempts;
    if (Acceptable(*llt, min_pivot)) {
      r.ok = true;
      r.jitter = jitter;
      return r;
    }
  }
  return r;
}

}  // namespace btrl::bo
