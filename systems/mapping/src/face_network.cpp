#include "selfsim/mapping/face_network.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "selfsim/util/error.hpp"

namespace selfsim::mapping {

namespace {

struct Net {
  Eigen::MatrixXd w1, w2;
  Eigen::VectorXd b1, b2;

  [[nodiscard]] Eigen::Index size() const { return w1.size() + b1.size() + w2.size() + b2.size(); }
  [[nodiscard]] Eigen::VectorXd pack() const {
    Eigen::VectorXd p(size());
    p << w1.reshaped(), b1, w2.reshaped(), b2;
    return p;
  }
  void unpack(const Eigen::VectorXd& p) {
    Eigen::Index at = 0;
    const auto take = [&](Eigen::Index n) {
      auto seg = p.segment(at, n);
      at += n;
      return seg;
    };
    w1.reshaped() = take(w1.size());
    b1 = take(b1.size());
    w2.reshaped() = take(w2.size());
    b2 = take(b2.size());
  }
};

// Residuals (outputs x samples, then the decay terms) and their Jacobian.
double residuals(const Net& n, const Eigen::MatrixXd& x, const Eigen::MatrixXd& y, double decay, Eigen::VectorXd& r,
                 Eigen::MatrixXd* jacobian) {
  const Eigen::Index samples = x.cols(), outs = y.rows(), hidden = n.w1.rows(), ins = x.rows();
  const Eigen::Index p = n.size();
  r.resize(outs * samples + p);
  if (jacobian) jacobian->setZero(outs * samples + p, p);
  const Eigen::Index w2_at = n.w1.size() + n.b1.size(), b2_at = w2_at + n.w2.size();
  for (Eigen::Index s = 0; s < samples; ++s) {
    const Eigen::VectorXd h = (n.w1 * x.col(s) + n.b1).array().tanh();
    r.segment(s * outs, outs) = n.w2 * h + n.b2 - y.col(s);
    if (!jacobian) continue;
    const Eigen::ArrayXd slope = 1.0 - h.array().square();
    for (Eigen::Index o = 0; o < outs; ++o) {
      auto row = jacobian->row(s * outs + o);
      for (Eigen::Index k = 0; k < hidden; ++k) {
        const double g = n.w2(o, k) * slope[k];
        for (Eigen::Index i = 0; i < ins; ++i) row[i * hidden + k] = g * x(i, s);  // w1 is column-major
        row[n.w1.size() + k] = g;
        row[w2_at + k * outs + o] = h[k];
      }
      row[b2_at + o] = 1.0;
    }
  }
  const double root = std::sqrt(decay);
  r.tail(p) = root * n.pack();
  if (jacobian) jacobian->bottomRows(p).diagonal().setConstant(root);
  return r.squaredNorm();
}

}  // namespace

FaceFitReport FaceNetwork::fit(const Eigen::MatrixXd& inputs, const Eigen::MatrixXd& outputs,
                               const FaceNetworkOptions& options) {
  if (inputs.cols() != outputs.cols()) {
    throw Error("the face map was given " + std::to_string(inputs.cols()) + " inputs and " +
                std::to_string(outputs.cols()) + " outputs: one of each per sample");
  }
  if (inputs.cols() < 2) throw Error("the face map needs at least 2 samples, not " + std::to_string(inputs.cols()));
  if (inputs.rows() == 0 || outputs.rows() == 0) throw Error("the face map needs inputs and outputs");
  if (!inputs.allFinite() || !outputs.allFinite()) throw Error("the face map's samples hold a NaN or an infinity");
  if (options.hidden < 1 || options.iterations < 1 || options.starts < 1) {
    throw Error("the face map needs at least one hidden node, iteration and start");
  }
  const auto stats = [](const Eigen::MatrixXd& m, Eigen::VectorXd& mean, Eigen::VectorXd& scale) {
    mean = m.rowwise().mean();
    scale = ((m.colwise() - mean).array().square().rowwise().mean()).sqrt();
    for (Eigen::Index i = 0; i < scale.size(); ++i) {
      if (!(scale[i] > 1e-12)) scale[i] = 1.0;  // a dimension that never changes
    }
  };
  Eigen::VectorXd in_mean, in_scale, out_mean, out_scale;
  stats(inputs, in_mean, in_scale);
  stats(outputs, out_mean, out_scale);
  const Eigen::MatrixXd x = (inputs.colwise() - in_mean).array().colwise() / in_scale.array();
  const Eigen::MatrixXd y = (outputs.colwise() - out_mean).array().colwise() / out_scale.array();

  std::mt19937_64 random(options.seed);
  Net best;
  double best_loss = std::numeric_limits<double>::infinity();
  for (int start = 0; start < options.starts; ++start) {
    Net n;
    std::normal_distribution<double> normal(0.0, 1.0);
    n.w1 = Eigen::MatrixXd::NullaryExpr(options.hidden, x.rows(), [&] { return normal(random) / std::sqrt(x.rows()); });
    n.b1 = Eigen::VectorXd::NullaryExpr(options.hidden, [&] { return 0.1 * normal(random); });
    n.w2 = Eigen::MatrixXd::NullaryExpr(y.rows(), options.hidden,
                                        [&] { return normal(random) / std::sqrt(options.hidden); });
    n.b2 = Eigen::VectorXd::Zero(y.rows());
    Eigen::VectorXd r, trial_r;
    Eigen::MatrixXd j;
    double loss = residuals(n, x, y, options.weight_decay, r, &j), mu = 1e-2;
    for (int it = 0; it < options.iterations; ++it) {
      const Eigen::MatrixXd jtj = j.transpose() * j;
      const Eigen::VectorXd g = j.transpose() * r;
      bool improved = false;
      for (int tries = 0; tries < 10 && !improved; ++tries) {
        Eigen::MatrixXd a = jtj;
        a.diagonal().array() += mu * (1.0 + jtj.diagonal().array());
        const Eigen::VectorXd step = a.ldlt().solve(-g);
        Net trial = n;
        trial.unpack(n.pack() + step);
        const double trial_loss = residuals(trial, x, y, options.weight_decay, trial_r, nullptr);
        if (std::isfinite(trial_loss) && trial_loss < loss) {
          const bool converged = loss - trial_loss < 1e-12 * (1.0 + loss);
          n = std::move(trial);
          loss = residuals(n, x, y, options.weight_decay, r, &j);
          mu = std::max(mu / 3.0, 1e-12);
          improved = true;
          if (converged) it = options.iterations;
        } else {
          mu *= 4.0;
        }
      }
      if (!improved) break;
    }
    if (loss < best_loss) {
      best_loss = loss;
      best = std::move(n);
    }
  }
  // Fold the standardisation into the weights: y = out_scale * (W2 tanh(W1 (x - m)/s + b1) + b2) + out_mean.
  w1_ = best.w1.array().rowwise() / in_scale.transpose().array();
  b1_ = best.b1 - w1_ * in_mean;
  w2_ = best.w2.array().colwise() * out_scale.array();
  b2_ = best.b2.cwiseProduct(out_scale) + out_mean;
  in_mean_ = in_mean, in_scale_ = in_scale, out_mean_ = out_mean, out_scale_ = out_scale;
  trained_ = true;
  FaceFitReport report;
  report.samples = static_cast<std::size_t>(inputs.cols());
  Eigen::VectorXd yhat(outputs.rows());
  double sq = 0.0;
  for (Eigen::Index s = 0; s < inputs.cols(); ++s) {
    map(inputs.col(s), yhat);
    sq += (yhat - outputs.col(s)).squaredNorm();
  }
  report.rms = std::sqrt(sq / static_cast<double>(outputs.size()));
  return report;
}

void FaceNetwork::restore(Eigen::MatrixXd hidden_weights, Eigen::VectorXd hidden_biases, Eigen::MatrixXd output_weights,
                          Eigen::VectorXd output_biases) {
  const Eigen::Index hidden = hidden_weights.rows();
  if (hidden == 0 || hidden_weights.cols() == 0 || hidden_biases.size() != hidden || output_weights.cols() != hidden ||
      output_weights.rows() == 0 || output_biases.size() != output_weights.rows()) {
    throw Error("a face map's weights do not fit together: " + std::to_string(hidden) + " hidden nodes of " +
                std::to_string(hidden_weights.cols()) + " inputs with " + std::to_string(hidden_biases.size()) +
                " biases, and " + std::to_string(output_weights.rows()) + " outputs of " +
                std::to_string(output_weights.cols()) + " hidden nodes with " + std::to_string(output_biases.size()) +
                " biases");
  }
  if (!hidden_weights.allFinite() || !hidden_biases.allFinite() || !output_weights.allFinite() ||
      !output_biases.allFinite()) {
    throw Error("a face map's weights hold a NaN or an infinity");
  }
  w1_ = std::move(hidden_weights);
  b1_ = std::move(hidden_biases);
  w2_ = std::move(output_weights);
  b2_ = std::move(output_biases);
  trained_ = true;
}

void FaceNetwork::map(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> y) const {
  y.noalias() = w2_ * (w1_ * x + b1_).array().tanh().matrix();
  y += b2_;
}

std::optional<Eigen::VectorXd> normalised_face_points(const mocap::FaceFrame& frame,
                                                      const std::vector<std::string>& points) {
  const auto nose = frame.index_of("nose_tip");
  const auto left = frame.index_of("left_eye_inner"), right = frame.index_of("right_eye_inner");
  if (!nose || !left || !right || *nose >= frame.points.size() || *left >= frame.points.size() ||
      *right >= frame.points.size()) {
    return std::nullopt;
  }
  const Eigen::Vector2d across = frame.points[*left] - frame.points[*right];
  const double length = across.norm();
  if (!(length > 1e-9) || !frame.points[*nose].allFinite()) return std::nullopt;
  const double angle = std::atan2(across.y(), across.x());
  const Eigen::Matrix2d level = Eigen::Rotation2Dd(-angle).toRotationMatrix();
  Eigen::VectorXd out(static_cast<Eigen::Index>(2 * points.size()));
  for (std::size_t k = 0; k < points.size(); ++k) {
    const auto i = frame.index_of(points[k]);
    if (!i || *i >= frame.points.size() || !frame.points[*i].allFinite()) return std::nullopt;
    out.segment<2>(static_cast<Eigen::Index>(2 * k)) = level * (frame.points[*i] - frame.points[*nose]) / length;
  }
  return out;
}

}  // namespace selfsim::mapping
