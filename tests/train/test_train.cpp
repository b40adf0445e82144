// Trainer: gradient check (all activations), determinism (seed, thread count), learning and
// early stopping, standardisation, host Jacobian, model files, input validation.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

#include <sys/resource.h>
#include <unistd.h>

#include "train/rng.hpp"
#include "train/train.hpp"
#include "../support/address_space_cap.hpp"

using fmp::Activation;
namespace tr = fmp::train;

namespace {

void toy_data(Eigen::Index n, std::uint64_t seed, Eigen::MatrixXd& X, Eigen::MatrixXd& Y) {
  std::mt19937_64 rng(seed);
  X.resize(n, 3);
  Y.resize(n, 2);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double a = tr::uniform(rng, -1, 1), b = tr::uniform(rng, -2, 2), c = tr::uniform(rng, 5, 6);
    X.row(i) << a, b, c;
    Y.row(i) << std::sin(2 * a) + 0.3 * b, 10.0 + 4.0 * a * b - (c - 5.5);
  }
}

tr::Model random_model(Activation act, std::uint64_t seed) {
  tr::Model m = tr::make_model(3, 2, 5, 2, act, seed);
  std::mt19937_64 rng(seed + 100);
  for (auto& b : m.biases)
    for (Eigen::Index i = 0; i < b.size(); ++i) b(i) = tr::uniform(rng, -0.5, 0.5);
  return m;
}


void set_param(tr::Model& m, int index, double value) {
  int k = 0;
  for (int l = 0; l <= m.depth; ++l) {
    for (Eigen::Index r = 0; r < m.weights[l].rows(); ++r)
      for (Eigen::Index c = 0; c < m.weights[l].cols(); ++c, ++k)
        if (k == index) { m.weights[l](r, c) = value; return; }
    for (Eigen::Index r = 0; r < m.biases[l].size(); ++r, ++k)
      if (k == index) { m.biases[l](r) = value; return; }
  }
}

}  // namespace

TEST_CASE("mt19937_64 and the portable draws are reproducible", "[train]") {
  std::mt19937_64 rng;  // default seed 5489
  rng.discard(9999);
  CHECK(rng() == 9981545732273789042ULL);  // value required by the C++ standard
  std::mt19937_64 a(42), b(42);
  for (int i = 0; i < 1000; ++i) {
    const double u = tr::uniform01(a);
    CHECK(u == tr::uniform01(b));
    CHECK(u >= 0.0);
    CHECK(u < 1.0);
    const auto k = tr::uniform_below(a, 7);
    CHECK(k == tr::uniform_below(b, 7));
    CHECK(k < 7u);
  }
}

TEST_CASE("Backprop gradient matches central finite differences", "[train]") {
  const Activation acts[] = {Activation::relu, Activation::tanh, Activation::softplus,
                             Activation::silu};
  Eigen::MatrixXd X, Y;
  toy_data(7, 3, X, Y);
  const Eigen::MatrixXd Xs = X.transpose(), Ys = Y.transpose();
  const Eigen::Vector2d w(0.25, 6.25);
  for (Activation act : acts) {
    INFO("activation " << fmp::to_string(act));
    tr::Model m = random_model(act, 11);
    Eigen::VectorXd g;
    const double loss = tr::loss_and_gradient(m, Xs, Ys, w, g);
    REQUIRE(g.size() == m.param_count());
    // Independent loss from predict() (the scaling of make_model is the identity).
    const Eigen::MatrixXd e = m.predict(X) - Y;
    CHECK(loss == Approx((e.array().square().rowwise() * w.transpose().array()).sum() / 7.0).epsilon(1e-12));
    const std::vector<double> p = m.firmware_params();
    const double h = act == Activation::relu ? 1e-7 : 1e-6;
    for (int i = 0; i < m.param_count(); ++i) {
      tr::Model mp = m, mm = m;
      set_param(mp, i, p[i] + h);
      set_param(mm, i, p[i] - h);
      Eigen::VectorXd unused;
      const double fd = (tr::loss_and_gradient(mp, Xs, Ys, w, unused) -
                         tr::loss_and_gradient(mm, Xs, Ys, w, unused)) / (2 * h);
      INFO("parameter " << i);
      CHECK(std::abs(fd - g(i)) <= 1e-5 * std::max(1.0, std::abs(g(i))));
    }
  }
}

TEST_CASE("Host Jacobian matches finite differences of predict", "[train]") {
  for (Activation act : {Activation::tanh, Activation::silu, Activation::softplus}) {
    tr::Model m = random_model(act, 5);
    m.in_offset << 0.1, -0.2, 5.0;
    m.in_scale << 2.0, 0.5, 0.1;
    m.out_offset << 1.0, -3.0;
    m.out_scale << 0.2, 7.0;
    const Eigen::Vector3d x(0.3, -0.1, 5.05);
    const Eigen::MatrixXd J = m.jacobian(x);
    for (int j = 0; j < 3; ++j) {
      const double h = 1e-6 * m.in_scale(j);
      Eigen::Vector3d xp = x, xm = x;
      xp(j) += h;
      xm(j) -= h;
      const Eigen::VectorXd fd = (m.predict_one(xp) - m.predict_one(xm)) / (2 * h);
      for (int k = 0; k < 2; ++k) CHECK(fd(k) == Approx(J(k, j)).epsilon(1e-6).margin(1e-8));
    }
  }
}

TEST_CASE("Training is deterministic for a seed and any thread count", "[train]") {
  Eigen::MatrixXd X, Y;
  toy_data(3000, 1, X, Y);
  tr::TrainConfig cfg;
  cfg.width = 16;
  cfg.depth = 2;
  cfg.max_epochs = 3;
  cfg.batch = 300;  // several gradient chunks per batch
  cfg.progress = false;
  cfg.seed = 9;
  cfg.threads = 1;
  const tr::TrainResult a = tr::train(X, Y, cfg);
  const tr::TrainResult b = tr::train(X, Y, cfg);
  cfg.threads = 2;
  const tr::TrainResult c = tr::train(X, Y, cfg);
  cfg.threads = 3;
  const tr::TrainResult d = tr::train(X, Y, cfg);
  cfg.seed = 10;
  const tr::TrainResult e = tr::train(X, Y, cfg);
  const auto pa = a.model.firmware_params();
  CHECK(pa == b.model.firmware_params());
  CHECK(pa == c.model.firmware_params());
  CHECK(pa == d.model.firmware_params());
  CHECK(pa != e.model.firmware_params());
  CHECK(a.validation.weighted_rms_total == c.validation.weighted_rms_total);
  CHECK(a.iterations == 3 * 8);  // 2400 training samples / 300 per batch
}

TEST_CASE("Training fits a smooth function, stops early and standardises", "[train]") {
  Eigen::MatrixXd X, Y;
  toy_data(4000, 2, X, Y);
  tr::TrainConfig cfg;
  cfg.width = 32;
  cfg.depth = 2;
  cfg.activation = Activation::tanh;
  cfg.batch = 64;
  cfg.lr = 3e-3;
  cfg.max_epochs = 400;
  cfg.patience = 5;
  cfg.min_delta = 0.05;  // coarse, so that the patience runs out quickly
  cfg.val_fraction = 0.2;
  cfg.test_fraction = 0.1;
  cfg.output_weights = Eigen::Vector2d(1.0, 0.5);
  cfg.progress = false;
  cfg.threads = 1;
  const tr::TrainResult r = tr::train(X, Y, cfg);
  CHECK(r.stop == tr::StopReason::early_stopping);
  CHECK(r.epochs < cfg.max_epochs);
  CHECK(r.epochs == r.best_epoch + cfg.patience);
  CHECK(r.train.samples + r.validation.samples + r.test.samples == 4000);
  CHECK(r.test.samples == 400);
  CHECK(r.validation.samples == 800);
  // Output ranges: y0 in about [-1.5, 1.5], y1 in about [2, 18]; a fit well below that.
  CHECK(r.test.rms(0) < 0.05);
  CHECK(r.test.rms(1) < 0.3);
  CHECK(r.test.weighted_rms(1) == Approx(std::sqrt(0.5) * r.test.rms(1)));
  // The stored scaling is the training split's mean / std (inputs: U(-1,1), U(-2,2), U(5,6)).
  CHECK(r.model.in_offset(2) == Approx(5.5).margin(0.02));
  CHECK(r.model.in_scale(0) == Approx(1 / std::sqrt(3.0)).epsilon(0.03));
  CHECK(r.model.in_scale(1) == Approx(2 / std::sqrt(3.0)).epsilon(0.03));
  CHECK(r.model.out_offset(1) == Approx(10.0).margin(0.2));
  // evaluate() on the whole set agrees with the split metrics in size.
  const tr::SplitMetrics all = tr::evaluate(r.model, X, Y, cfg.output_weights);
  CHECK(all.rms(0) < 0.05);
  CHECK(r.samples_per_second > 0);
}

TEST_CASE("Time limit and max epochs stop training", "[train]") {
  Eigen::MatrixXd X, Y;
  toy_data(500, 4, X, Y);
  tr::TrainConfig cfg;
  cfg.width = 8;
  cfg.max_epochs = 2;
  cfg.progress = false;
  CHECK(tr::train(X, Y, cfg).stop == tr::StopReason::max_epochs);
  cfg.max_epochs = 1000000;
  cfg.patience = 1000000;
  cfg.time_limit_s = 0.2;
  const tr::TrainResult r = tr::train(X, Y, cfg);
  CHECK(r.stop == tr::StopReason::time_limit);
  CHECK(r.model.firmware_params().size() == static_cast<std::size_t>(r.model.param_count()));
}

TEST_CASE("Model files round-trip exactly", "[train]") {
  tr::Model m = random_model(Activation::silu, 3);
  m.in_scale << 0.1, 1.0 / 3.0, 7.0;
  const std::string path = std::string(FMP_BINARY_DIR) + "/test_train_model.txt";
  tr::save_model(m, path);
  const tr::Model n = tr::load_model(path);
  CHECK(n.activation == Activation::silu);
  CHECK(n.firmware_params() == m.firmware_params());
  CHECK(n.in_scale == m.in_scale);
  std::remove(path.c_str());
  CHECK_THROWS(tr::load_model(path));
}

TEST_CASE("Model files with huge shapes are refused before allocating", "[train]") {
  // Found by fuzz_model_file (tests/fuzz/corpus/model_file/regression_*): the shape line sized
  // the scaling vectors and every layer before a number was read, so a 40-byte file could ask
  // for 16 GB (inputs = 2e9) or 7 GB filled with random weights (width = 30000).
  const std::string path = std::string(FMP_BINARY_DIR) + "/test_train_huge_model.txt";
  const std::string tail = "in_offset 0\nin_scale 1\nout_offset 0\nout_scale 1\nparams 0\n";
  auto error_of = [&](const std::string& text) -> std::string {
    std::ofstream(path) << text;
    try {
      tr::load_model(path);
    } catch (const std::runtime_error& e) {
      return e.what();
    } catch (const std::exception& e) {
      return std::string("not a runtime_error: ") + e.what();
    }
    return "no error";
  };
  fmp::test::with_address_space_cap([&] {
    CHECK_THAT(error_of("fmp-mlp 1\nshape 2000000000 1 1 1 tanh\nin_offset 0\n"),
               Catch::Contains("truncated 'in_offset'"));
    CHECK_THAT(error_of("fmp-mlp 1\nshape 1 1 30000 2 tanh\n" + tail), Catch::Contains("truncated 'params'"));
    CHECK_THAT(error_of("fmp-mlp 1\nshape 1 1 50000 1000 tanh\n" + tail),
               Catch::Contains("too many parameters"));
  });
  std::remove(path.c_str());
}

TEST_CASE("Invalid data and settings are refused", "[train]") {
  Eigen::MatrixXd X, Y;
  toy_data(100, 4, X, Y);
  tr::TrainConfig cfg;
  cfg.progress = false;
  cfg.max_epochs = 1;
  tr::TrainConfig bad = cfg;
  bad.output_weights = Eigen::Vector3d::Ones();
  CHECK_THROWS_AS(tr::train(X, Y, bad), std::invalid_argument);
  bad = cfg;
  bad.val_fraction = 0.0;
  CHECK_THROWS_AS(tr::train(X, Y, bad), std::invalid_argument);
  bad = cfg;
  bad.batch = 0;
  CHECK_THROWS_AS(tr::train(X, Y, bad), std::invalid_argument);
  Eigen::MatrixXd Xn = X;
  Xn(3, 1) = std::nan("");
  CHECK_THROWS_AS(tr::train(Xn, Y, cfg), std::invalid_argument);
  CHECK_THROWS_AS(tr::train(X, Y.topRows(50), cfg), std::invalid_argument);
  CHECK_THROWS_AS(tr::parse_activation("sigmoid"), std::invalid_argument);
}
