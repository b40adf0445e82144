#include "train/train.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <functional>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <vector>

#include <unistd.h>

#include "train/rng.hpp"

namespace fmp::train {

const char* to_string(StopReason r) {
  switch (r) {
    case StopReason::early_stopping: return "early_stopping";
    case StopReason::max_epochs: return "max_epochs";
    case StopReason::time_limit: return "time_limit";
    case StopReason::non_finite: return "non_finite";
  }
  return "unknown";
}

namespace {

using RowMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using CMapW = Eigen::Map<const RowMat>;
using MapW = Eigen::Map<RowMat>;

// Samples per gradient chunk. The batch is cut into chunks of this size whatever the thread
// count, and chunk gradients are summed in chunk order: results do not depend on threads.
constexpr Eigen::Index kChunk = 256;
constexpr Eigen::Index kEvalChunk = 4096;

struct Layout {
  int inputs, outputs, width, depth;
  std::vector<Eigen::Index> w_off, b_off;
  Eigen::Index count = 0;
  Layout(int in, int out, int w, int d) : inputs(in), outputs(out), width(w), depth(d) {
    for (int l = 0; l <= d; ++l) {
      w_off.push_back(count);
      count += Eigen::Index{fan_out(l)} * fan_in(l);
      b_off.push_back(count);
      count += fan_out(l);
    }
  }
  int fan_in(int l) const { return l == 0 ? inputs : width; }
  int fan_out(int l) const { return l == depth ? outputs : width; }
};

Eigen::VectorXd to_flat(const Model& m) {
  const std::vector<double> p = m.firmware_params();
  return Eigen::Map<const Eigen::VectorXd>(p.data(), static_cast<Eigen::Index>(p.size()));
}

void from_flat(const Eigen::VectorXd& theta, const Layout& L, Model& m) {
  for (int l = 0; l <= L.depth; ++l) {
    m.weights[l] = CMapW(theta.data() + L.w_off[l], L.fan_out(l), L.fan_in(l));
    m.biases[l] = theta.segment(L.b_off[l], L.fan_out(l));
  }
}

template <bool WithDerivative>
void activate(Activation act, const Eigen::ArrayXXd& z, Eigen::ArrayXXd& a, Eigen::ArrayXXd& d) {
  switch (act) {
    case Activation::relu:
      mlp_detail::apply_activation<Activation::relu, WithDerivative>(z, a, d);
      break;
    case Activation::tanh:
      mlp_detail::apply_activation<Activation::tanh, WithDerivative>(z, a, d);
      break;
    case Activation::softplus:
      mlp_detail::apply_activation<Activation::softplus, WithDerivative>(z, a, d);
      break;
    case Activation::silu:
      mlp_detail::apply_activation<Activation::silu, WithDerivative>(z, a, d);
      break;
  }
}

struct Work {
  std::vector<Eigen::ArrayXXd> A;  // A[l]: input of layer l (A[0] = X)
  std::vector<Eigen::ArrayXXd> D;  // D[l]: f'(z) of hidden layer l-1's output (index l)
  Eigen::ArrayXXd Z;
  Eigen::MatrixXd G, G2;
  Eigen::VectorXd grad;
  Eigen::VectorXd sse;  // per-output sum of weighted squared errors
  double loss = 0;
};

// Loss sum over the columns of X, Y (standardised units, weights w) and, if wanted, its
// gradient into work.grad (overwritten).
void forward_backward(const Layout& L, Activation act, const Eigen::VectorXd& theta,
                      const Eigen::Ref<const Eigen::MatrixXd>& X,
                      const Eigen::Ref<const Eigen::MatrixXd>& Y, const Eigen::VectorXd& w,
                      bool want_grad, Work& ws) {
  const Eigen::Index n = X.cols();
  ws.A.resize(static_cast<std::size_t>(L.depth + 1));
  ws.D.resize(static_cast<std::size_t>(L.depth + 1));
  ws.A[0] = X.array();
  for (int l = 0; l <= L.depth; ++l) {
    const CMapW W(theta.data() + L.w_off[l], L.fan_out(l), L.fan_in(l));
    const auto b = theta.segment(L.b_off[l], L.fan_out(l));
    ws.G.noalias() = W * ws.A[l].matrix();
    ws.Z = (ws.G.colwise() + b).array();
    if (l < L.depth) {
      ws.A[l + 1].resize(L.fan_out(l), n);
      if (want_grad) {
        ws.D[l + 1].resize(L.fan_out(l), n);
        activate<true>(act, ws.Z, ws.A[l + 1], ws.D[l + 1]);
      } else {
        activate<false>(act, ws.Z, ws.A[l + 1], ws.D[l + 1]);
      }
    }
  }
  ws.Z -= Y.array();  // residual
  ws.sse = (ws.Z.square().colwise() * w.array()).rowwise().sum().matrix();
  ws.loss = ws.sse.sum();
  if (!want_grad) return;
  ws.grad.resize(L.count);
  ws.G = (2.0 * (ws.Z.colwise() * w.array())).matrix();
  for (int l = L.depth; l >= 0; --l) {
    const CMapW W(theta.data() + L.w_off[l], L.fan_out(l), L.fan_in(l));
    MapW gW(ws.grad.data() + L.w_off[l], L.fan_out(l), L.fan_in(l));
    gW.noalias() = ws.G * ws.A[l].matrix().transpose();
    ws.grad.segment(L.b_off[l], L.fan_out(l)) = ws.G.rowwise().sum();
    if (l > 0) {
      ws.G2.noalias() = W.transpose() * ws.G;
      ws.G = (ws.G2.array() * ws.D[l]).matrix();
    }
  }
}

// Static round-robin thread pool: task t runs on thread t % n; run() returns when all are done.
class Pool {
 public:
  explicit Pool(int threads) : n_(std::max(1, threads)) {
    for (int i = 1; i < n_; ++i) workers_.emplace_back([this, i] { loop(i); });
  }
  ~Pool() {
    {
      std::lock_guard<std::mutex> lock(m_);
      stop_ = true;
      ++generation_;
    }
    cv_.notify_all();
    for (auto& t : workers_) t.join();
  }
  int size() const { return n_; }
  void run(int tasks, const std::function<void(int)>& fn) {
    if (n_ == 1 || tasks <= 1) {
      for (int t = 0; t < tasks; ++t) fn(t);
      return;
    }
    {
      std::lock_guard<std::mutex> lock(m_);
      fn_ = &fn;
      tasks_ = tasks;
      pending_ = n_ - 1;
      ++generation_;
    }
    cv_.notify_all();
    for (int t = 0; t < tasks; t += n_) fn(t);
    std::unique_lock<std::mutex> lock(m_);
    done_cv_.wait(lock, [this] { return pending_ == 0; });
  }

 private:
  void loop(int id) {
    unsigned long long seen = 0;
    for (;;) {
      const std::function<void(int)>* fn = nullptr;
      int tasks = 0;
      {
        std::unique_lock<std::mutex> lock(m_);
        cv_.wait(lock, [&] { return generation_ != seen; });
        seen = generation_;
        if (stop_) return;
        fn = fn_;
        tasks = tasks_;
      }
      for (int t = id; t < tasks; t += n_) (*fn)(t);
      {
        std::lock_guard<std::mutex> lock(m_);
        --pending_;
      }
      done_cv_.notify_one();
    }
  }
  int n_;
  std::vector<std::thread> workers_;
  std::mutex m_;
  std::condition_variable cv_, done_cv_;
  unsigned long long generation_ = 0;
  const std::function<void(int)>* fn_ = nullptr;
  int tasks_ = 0;
  int pending_ = 0;
  bool stop_ = false;
};

// Per-output weighted sums of squared errors over all columns (standardised units).
Eigen::VectorXd sum_sq_errors(const Layout& L, Activation act, const Eigen::VectorXd& theta,
                              const Eigen::MatrixXd& X, const Eigen::MatrixXd& Y,
                              const Eigen::VectorXd& w, Pool& pool, std::vector<Work>& works) {
  const Eigen::Index n = X.cols();
  const int chunks = static_cast<int>((n + kEvalChunk - 1) / kEvalChunk);
  std::vector<Eigen::VectorXd> part(static_cast<std::size_t>(chunks));
  pool.run(chunks, [&](int c) {
    const Eigen::Index s = Eigen::Index{c} * kEvalChunk;
    const Eigen::Index m = std::min(kEvalChunk, n - s);
    Work& ws = works[static_cast<std::size_t>(c % pool.size())];
    forward_backward(L, act, theta, X.middleCols(s, m), Y.middleCols(s, m), w, false, ws);
    part[static_cast<std::size_t>(c)] = ws.sse;
  });
  Eigen::VectorXd total = Eigen::VectorXd::Zero(Y.rows());
  for (const auto& p : part) total += p;  // fixed order
  return total;
}

SplitMetrics metrics_from_sse(const Eigen::VectorXd& sse_std, Eigen::Index n,
                              const Eigen::VectorXd& out_scale, const Eigen::VectorXd& w) {
  SplitMetrics m;
  m.samples = n;
  if (n == 0) {
    m.rms = Eigen::VectorXd::Zero(sse_std.size());
    m.weighted_rms = m.rms;
    return m;
  }
  // sse_std was computed with unit weights in standardised units.
  const Eigen::ArrayXd mse = sse_std.array() * out_scale.array().square() / static_cast<double>(n);
  m.rms = mse.sqrt().matrix();
  m.weighted_rms = (mse * w.array()).sqrt().matrix();
  m.weighted_rms_total = std::sqrt((mse * w.array()).sum());
  return m;
}

void check_data(const Eigen::MatrixXd& X, const Eigen::MatrixXd& Y) {
  if (X.rows() != Y.rows()) throw std::invalid_argument("X and Y have different row counts");
  if (X.cols() < 1 || Y.cols() < 1) throw std::invalid_argument("X and Y need columns");
  if (!X.allFinite() || !Y.allFinite()) throw std::invalid_argument("non-finite training data");
}

std::string format_duration(double s) {
  char buf[32];
  if (s < 120) std::snprintf(buf, sizeof buf, "%.1f s", s);
  else if (s < 7200) std::snprintf(buf, sizeof buf, "%.1f min", s / 60);
  else std::snprintf(buf, sizeof buf, "%.1f h", s / 3600);
  return buf;
}

}  // namespace

SplitMetrics evaluate(const Model& model, const Eigen::MatrixXd& X, const Eigen::MatrixXd& Y,
                      const Eigen::VectorXd& output_weights) {
  check_data(X, Y);
  if (Y.cols() != model.outputs || X.cols() != model.inputs)
    throw std::invalid_argument("evaluate: data does not match the model's shape");
  const Eigen::VectorXd w =
      output_weights.size() ? output_weights : Eigen::VectorXd::Ones(model.outputs);
  const Eigen::ArrayXXd e = (model.predict(X) - Y).array();
  SplitMetrics m;
  m.samples = X.rows();
  const Eigen::ArrayXd mse = e.square().colwise().mean().transpose();
  m.rms = mse.sqrt().matrix();
  m.weighted_rms = (mse * w.array()).sqrt().matrix();
  m.weighted_rms_total = std::sqrt((mse * w.array()).sum());
  return m;
}

double loss_and_gradient(const Model& model, const Eigen::MatrixXd& Xs, const Eigen::MatrixXd& Ys,
                         const Eigen::VectorXd& weights, Eigen::VectorXd& gradient) {
  model.validate();
  const Layout L(model.inputs, model.outputs, model.width, model.depth);
  Work ws;
  forward_backward(L, model.activation, to_flat(model), Xs, Ys, weights, true, ws);
  const double n = static_cast<double>(Xs.cols());
  gradient = ws.grad / n;
  return ws.loss / n;
}

TrainResult train(const Eigen::MatrixXd& X, const Eigen::MatrixXd& Y, const TrainConfig& cfg) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(Clock::now() - t0).count(); };

  check_data(X, Y);
  const int n_in = static_cast<int>(X.cols());
  const int n_out = static_cast<int>(Y.cols());
  if (cfg.width < 1 || cfg.depth < 1) throw std::invalid_argument("width and depth must be >= 1");
  if (!(cfg.lr > 0) || cfg.batch < 1 || cfg.max_epochs < 1 || cfg.patience < 1 ||
      !(cfg.min_delta >= 0) || cfg.threads < 0 || !(cfg.time_limit_s >= 0))
    throw std::invalid_argument("invalid training settings");
  if (!(cfg.val_fraction > 0) || !(cfg.test_fraction >= 0) ||
      !(cfg.val_fraction + cfg.test_fraction < 1))
    throw std::invalid_argument("need 0 < val_fraction, 0 <= test_fraction, sum < 1");
  Eigen::VectorXd w = cfg.output_weights.size() ? cfg.output_weights : Eigen::VectorXd::Ones(n_out);
  if (w.size() != n_out || !w.allFinite() || (w.array() < 0).any())
    throw std::invalid_argument("output_weights: one finite non-negative weight per output");

  // Split.
  const Eigen::Index N = X.rows();
  std::vector<Eigen::Index> idx(static_cast<std::size_t>(N));
  for (Eigen::Index i = 0; i < N; ++i) idx[static_cast<std::size_t>(i)] = i;
  std::mt19937_64 split_rng(mix_seed(cfg.seed, 2));
  shuffle(idx, split_rng);
  const auto n_test = static_cast<Eigen::Index>(std::llround(cfg.test_fraction * static_cast<double>(N)));
  const auto n_val = std::max<Eigen::Index>(
      1, static_cast<Eigen::Index>(std::llround(cfg.val_fraction * static_cast<double>(N))));
  const Eigen::Index n_train = N - n_test - n_val;
  if (n_train < 1) throw std::invalid_argument("not enough samples for the split");

  auto gather = [&](Eigen::Index from, Eigen::Index count, Eigen::MatrixXd& Xc, Eigen::MatrixXd& Yc) {
    Xc.resize(n_in, count);
    Yc.resize(n_out, count);
    for (Eigen::Index i = 0; i < count; ++i) {
      const Eigen::Index r = idx[static_cast<std::size_t>(from + i)];
      Xc.col(i) = X.row(r).transpose();
      Yc.col(i) = Y.row(r).transpose();
    }
  };
  Eigen::MatrixXd Xte, Yte, Xva, Yva, Xtr, Ytr;  // columns = samples
  gather(0, n_test, Xte, Yte);
  gather(n_test, n_val, Xva, Yva);
  gather(n_test + n_val, n_train, Xtr, Ytr);

  // Standardisation on the training split.
  Model model = make_model(n_in, n_out, cfg.width, cfg.depth, cfg.activation, cfg.seed);
  auto fit = [](const Eigen::MatrixXd& M, Eigen::VectorXd& off, Eigen::VectorXd& scale) {
    off = M.rowwise().mean();
    scale = ((M.colwise() - off).array().square().rowwise().mean()).sqrt().matrix();
    for (Eigen::Index k = 0; k < scale.size(); ++k)
      if (!(scale(k) > 1e-12 * std::max(1.0, std::abs(off(k))))) scale(k) = 1.0;
  };
  fit(Xtr, model.in_offset, model.in_scale);
  fit(Ytr, model.out_offset, model.out_scale);
  auto standardise = [&](Eigen::MatrixXd& Xc, Eigen::MatrixXd& Yc) {
    Xc = ((Xc.colwise() - model.in_offset).array().colwise() / model.in_scale.array()).matrix();
    Yc = ((Yc.colwise() - model.out_offset).array().colwise() / model.out_scale.array()).matrix();
  };
  standardise(Xtr, Ytr);
  standardise(Xva, Yva);
  standardise(Xte, Yte);
  // Loss in original units = loss in standardised units with w_k * out_scale_k^2.
  const Eigen::VectorXd w_eff = (w.array() * model.out_scale.array().square()).matrix();
  const Eigen::VectorXd ones = Eigen::VectorXd::Ones(n_out);

  const Layout L(n_in, n_out, cfg.width, cfg.depth);
  Eigen::VectorXd theta = to_flat(model);
  Eigen::VectorXd best_theta = theta;
  Eigen::VectorXd m1 = Eigen::VectorXd::Zero(L.count), m2 = Eigen::VectorXd::Zero(L.count);
  Eigen::VectorXd grad(L.count);

  int threads = cfg.threads;
  if (threads == 0) threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  Pool pool(threads);
  const Eigen::Index max_chunks = (std::min<Eigen::Index>(cfg.batch, n_train) + kChunk - 1) / kChunk;
  std::vector<Work> works(static_cast<std::size_t>(std::max<Eigen::Index>(max_chunks, threads)));
  std::vector<double> chunk_loss(static_cast<std::size_t>(max_chunks));

  std::vector<Eigen::Index> perm(static_cast<std::size_t>(n_train));
  for (Eigen::Index i = 0; i < n_train; ++i) perm[static_cast<std::size_t>(i)] = i;
  std::mt19937_64 shuffle_rng(mix_seed(cfg.seed, 3));

  const bool tty = cfg.progress && isatty(STDERR_FILENO);
  auto val_loss_of = [&](const Eigen::VectorXd& th) {
    return sum_sq_errors(L, cfg.activation, th, Xva, Yva, w_eff, pool, works).sum() /
           static_cast<double>(n_val);
  };

  TrainResult res;
  double best_val = val_loss_of(theta);
  res.best_epoch = 0;
  int since_best = 0;
  long long it = 0;
  double samples_done = 0;
  const double b1 = 0.9, b2 = 0.999, eps = 1e-8;
  double b1t = 1, b2t = 1;
  Eigen::MatrixXd Xb, Yb;
  bool stop = false;
  double last_print = 0;
  double train_time = 0;
  int epoch = 0;
  for (epoch = 1; epoch <= cfg.max_epochs && !stop; ++epoch) {
    shuffle(perm, shuffle_rng);
    double epoch_loss = 0;
    Eigen::Index epoch_n = 0;
    const auto te0 = Clock::now();
    for (Eigen::Index start = 0; start < n_train; start += cfg.batch) {
      const Eigen::Index nb = std::min<Eigen::Index>(cfg.batch, n_train - start);
      Xb.resize(n_in, nb);
      Yb.resize(n_out, nb);
      for (Eigen::Index i = 0; i < nb; ++i) {
        const Eigen::Index c = perm[static_cast<std::size_t>(start + i)];
        Xb.col(i) = Xtr.col(c);
        Yb.col(i) = Ytr.col(c);
      }
      const int chunks = static_cast<int>((nb + kChunk - 1) / kChunk);
      pool.run(chunks, [&](int c) {
        const Eigen::Index s = Eigen::Index{c} * kChunk;
        const Eigen::Index m = std::min(kChunk, nb - s);
        Work& ws = works[static_cast<std::size_t>(c)];
        forward_backward(L, cfg.activation, theta, Xb.middleCols(s, m), Yb.middleCols(s, m),
                         w_eff, true, ws);
        chunk_loss[static_cast<std::size_t>(c)] = ws.loss;
      });
      grad = works[0].grad;
      double loss = chunk_loss[0];
      for (int c = 1; c < chunks; ++c) {  // fixed order
        grad += works[static_cast<std::size_t>(c)].grad;
        loss += chunk_loss[static_cast<std::size_t>(c)];
      }
      grad /= static_cast<double>(nb);
      epoch_loss += loss;
      epoch_n += nb;
      if (!std::isfinite(loss) || !grad.allFinite()) {
        res.stop = StopReason::non_finite;
        stop = true;
        break;
      }
      // Adam.
      b1t *= b1;
      b2t *= b2;
      m1 = b1 * m1 + (1 - b1) * grad;
      m2 = b2 * m2 + (1 - b2) * grad.cwiseAbs2();
      const double step = cfg.lr * std::sqrt(1 - b2t) / (1 - b1t);
      theta.array() -= step * m1.array() / (m2.array().sqrt() + eps * std::sqrt(1 - b2t));
      ++it;
      samples_done += static_cast<double>(nb);
      const double now = elapsed();
      if (tty && now - last_print > 1.0) {
        last_print = now;
        std::fprintf(stderr, "\r  epoch %d/%d  it %lld  batch loss %.4g   ", epoch, cfg.max_epochs,
                     it, loss / static_cast<double>(nb));
      }
      if (cfg.time_limit_s > 0 && now >= cfg.time_limit_s) {
        res.stop = StopReason::time_limit;
        stop = true;
        break;
      }
    }
    train_time += std::chrono::duration<double>(Clock::now() - te0).count();
    if (res.stop == StopReason::non_finite) break;
    const double train_loss = epoch_n ? epoch_loss / static_cast<double>(epoch_n) : 0.0;
    const double val = val_loss_of(theta);
    if (std::isfinite(val) && val < best_val * (1 - cfg.min_delta)) {
      best_val = val;
      best_theta = theta;
      res.best_epoch = epoch;
      since_best = 0;
    } else {
      ++since_best;
    }
    if (cfg.progress) {
      const double now = elapsed();
      double left = now / epoch * (cfg.max_epochs - epoch);
      if (cfg.time_limit_s > 0) left = std::min(left, std::max(0.0, cfg.time_limit_s - now));
      std::fprintf(stderr,
                   "%sepoch %d/%d  it %lld  train %.4g  val %.4g (best %.4g @%d)  elapsed %s  "
                   "left <= %s\n",
                   tty ? "\r" : "", epoch, cfg.max_epochs, it, train_loss, val, best_val,
                   res.best_epoch, format_duration(now).c_str(), format_duration(left).c_str());
    }
    if (!stop && since_best >= cfg.patience) {
      res.stop = StopReason::early_stopping;
      stop = true;
    }
  }
  res.epochs = std::min(epoch - 1, cfg.max_epochs);
  if (!stop) res.stop = StopReason::max_epochs;

  from_flat(best_theta, L, model);
  res.model = model;
  res.iterations = it;
  res.train = metrics_from_sse(sum_sq_errors(L, cfg.activation, best_theta, Xtr, Ytr, ones, pool, works),
                               n_train, model.out_scale, w);
  res.validation = metrics_from_sse(sum_sq_errors(L, cfg.activation, best_theta, Xva, Yva, ones, pool, works),
                                    n_val, model.out_scale, w);
  res.test = n_test ? metrics_from_sse(sum_sq_errors(L, cfg.activation, best_theta, Xte, Yte, ones, pool, works),
                                       n_test, model.out_scale, w)
                    : metrics_from_sse(Eigen::VectorXd::Zero(n_out), 0, model.out_scale, w);
  res.seconds = elapsed();
  res.samples_per_second = train_time > 0 ? samples_done / train_time : 0.0;
  return res;
}

}  // namespace fmp::train
