#include "train/model.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "train/rng.hpp"

namespace fmp::train {

Activation parse_activation(const std::string& name) {
  if (name == "relu") return Activation::relu;
  if (name == "tanh") return Activation::tanh;
  if (name == "softplus") return Activation::softplus;
  if (name == "silu") return Activation::silu;
  throw std::invalid_argument("unknown activation '" + name +
                              "' (expected relu, tanh, softplus or silu)");
}

namespace {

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

}  // namespace

Eigen::MatrixXd Model::predict(const Eigen::MatrixXd& X) const {
  if (X.cols() != inputs) throw std::invalid_argument("predict: wrong number of input columns");
  Eigen::MatrixXd h = (X.transpose().colwise() - in_offset).array().colwise() / in_scale.array();
  Eigen::ArrayXXd z, a, unused;
  for (int l = 0; l <= depth; ++l) {
    z = ((weights[l] * h).colwise() + biases[l]).array();
    if (l < depth) {
      a.resize(z.rows(), z.cols());
      activate<false>(activation, z, a, unused);
      h = a.matrix();
    } else {
      h = z.matrix();
    }
  }
  h = (h.array().colwise() * out_scale.array()).matrix().colwise() + out_offset;
  return h.transpose();
}

Eigen::VectorXd Model::predict_one(const Eigen::VectorXd& x) const {
  return predict(x.transpose()).row(0).transpose();
}

Eigen::MatrixXd Model::jacobian(const Eigen::VectorXd& x) const {
  // Forward mode: propagate dh/dx_s through the layers.
  Eigen::MatrixXd h = ((x - in_offset).array() / in_scale.array()).matrix();
  Eigen::MatrixXd T = Eigen::MatrixXd::Identity(inputs, inputs);
  Eigen::ArrayXXd z, a, d;
  for (int l = 0; l <= depth; ++l) {
    z = (weights[l] * h + biases[l]).array();
    T = weights[l] * T;
    if (l < depth) {
      a.resize(z.rows(), 1);
      d.resize(z.rows(), 1);
      activate<true>(activation, z, a, d);
      h = a.matrix();
      T = d.matrix().asDiagonal() * T;
    }
  }
  return out_scale.asDiagonal() * T * in_scale.cwiseInverse().asDiagonal();
}

std::vector<double> Model::firmware_params() const {
  std::vector<double> p;
  p.reserve(static_cast<std::size_t>(param_count()));
  for (int l = 0; l <= depth; ++l) {
    for (Eigen::Index r = 0; r < weights[l].rows(); ++r)
      for (Eigen::Index c = 0; c < weights[l].cols(); ++c) p.push_back(weights[l](r, c));
    for (Eigen::Index r = 0; r < biases[l].size(); ++r) p.push_back(biases[l](r));
  }
  return p;
}

int Model::param_count() const {
  int n = 0;
  for (int l = 0; l <= depth; ++l) {
    const int fi = l == 0 ? inputs : width;
    const int fo = l == depth ? outputs : width;
    n += fo * (fi + 1);
  }
  return n;
}

void Model::validate() const {
  auto fail = [](const std::string& m) { throw std::invalid_argument("invalid model: " + m); };
  if (inputs <= 0 || outputs <= 0 || width <= 0 || depth <= 0) fail("non-positive size");
  if (static_cast<int>(weights.size()) != depth + 1 ||
      static_cast<int>(biases.size()) != depth + 1)
    fail("layer count");
  for (int l = 0; l <= depth; ++l) {
    const int fi = l == 0 ? inputs : width;
    const int fo = l == depth ? outputs : width;
    if (weights[l].rows() != fo || weights[l].cols() != fi || biases[l].size() != fo)
      fail("shape of layer " + std::to_string(l));
    if (!weights[l].allFinite() || !biases[l].allFinite())
      fail("non-finite parameter in layer " + std::to_string(l));
  }
  if (in_offset.size() != inputs || in_scale.size() != inputs || out_offset.size() != outputs ||
      out_scale.size() != outputs)
    fail("scaling vector size");
  if (!in_offset.allFinite() || !in_scale.allFinite() || !out_offset.allFinite() ||
      !out_scale.allFinite() || (in_scale.array() == 0.0).any() ||
      (out_scale.array() == 0.0).any())
    fail("non-finite or zero scaling");
}

Model make_model(int inputs, int outputs, int width, int depth, Activation activation,
                 std::uint64_t seed) {
  if (inputs <= 0 || outputs <= 0 || width <= 0 || depth <= 0)
    throw std::invalid_argument("make_model: sizes must be positive");
  Model m;
  m.inputs = inputs;
  m.outputs = outputs;
  m.width = width;
  m.depth = depth;
  m.activation = activation;
  std::mt19937_64 rng(mix_seed(seed, 1));
  for (int l = 0; l <= depth; ++l) {
    const int fi = l == 0 ? inputs : width;
    const int fo = l == depth ? outputs : width;
    const bool he = activation != Activation::tanh && l < depth;
    const double a = he ? std::sqrt(6.0 / fi) : std::sqrt(6.0 / (fi + fo));
    Eigen::MatrixXd W(fo, fi);
    for (int r = 0; r < fo; ++r)  // fixed (row-major) draw order
      for (int c = 0; c < fi; ++c) W(r, c) = uniform(rng, -a, a);
    m.weights.push_back(W);
    m.biases.push_back(Eigen::VectorXd::Zero(fo));
  }
  m.in_offset = Eigen::VectorXd::Zero(inputs);
  m.in_scale = Eigen::VectorXd::Ones(inputs);
  m.out_offset = Eigen::VectorXd::Zero(outputs);
  m.out_scale = Eigen::VectorXd::Ones(outputs);
  return m;
}

namespace {
void write_vec(std::ostream& os, const char* tag, const double* v, Eigen::Index n) {
  os << tag;
  char buf[40];
  for (Eigen::Index i = 0; i < n; ++i) {
    std::snprintf(buf, sizeof buf, " %.17g", v[i]);
    os << buf;
  }
  os << '\n';
}
// Reads `tag` then n numbers. The vector grows as the numbers arrive, so a count taken from
// the file cannot size an allocation larger than the file itself.
std::vector<double> read_vec(std::istream& is, const char* tag, std::uint64_t n,
                             const std::string& path) {
  std::string t;
  if (!(is >> t) || t != tag) throw std::runtime_error(path + ": expected '" + tag + "'");
  std::vector<double> v;
  for (std::uint64_t i = 0; i < n; ++i) {
    double x = 0;
    if (!(is >> x)) throw std::runtime_error(path + ": truncated '" + tag + "'");
    v.push_back(x);
  }
  return v;
}
// Model::param_count() of a shape, in 64 bits (the int sum overflows for huge shapes).
std::uint64_t param_count_of(int inputs, int outputs, int width, int depth) {
  const std::uint64_t w = static_cast<std::uint64_t>(width);
  const std::uint64_t hidden_layer = w * (w + 1);  // < 2^62
  const std::uint64_t hidden_layers = static_cast<std::uint64_t>(depth) - 1;
  const std::uint64_t outer = w * (static_cast<std::uint64_t>(inputs) + 1) +
                              static_cast<std::uint64_t>(outputs) * (w + 1);  // < 2^63
  const std::uint64_t limit = std::numeric_limits<std::uint64_t>::max() / 2;
  if (hidden_layers != 0 && hidden_layer > limit / hidden_layers) return limit;
  return outer + hidden_layers * hidden_layer;
}
}  // namespace

void save_model(const Model& model, const std::string& path) {
  model.validate();
  std::ofstream os(path);
  if (!os) throw std::runtime_error("cannot write " + path);
  os << "fmp-mlp 1\n"
     << "shape " << model.inputs << ' ' << model.outputs << ' ' << model.width << ' '
     << model.depth << ' ' << to_string(model.activation) << '\n';
  write_vec(os, "in_offset", model.in_offset.data(), model.inputs);
  write_vec(os, "in_scale", model.in_scale.data(), model.inputs);
  write_vec(os, "out_offset", model.out_offset.data(), model.outputs);
  write_vec(os, "out_scale", model.out_scale.data(), model.outputs);
  const std::vector<double> p = model.firmware_params();
  write_vec(os, "params", p.data(), static_cast<Eigen::Index>(p.size()));
  if (!os) throw std::runtime_error("error writing " + path);
}

Model load_model(const std::string& path) {
  std::ifstream is(path);
  if (!is) throw std::runtime_error("cannot read " + path);
  std::string magic, tag, act;
  int version = 0;
  Model m;
  if (!(is >> magic >> version) || magic != "fmp-mlp" || version != 1)
    throw std::runtime_error(path + ": not an fmp-mlp 1 model file");
  if (!(is >> tag >> m.inputs >> m.outputs >> m.width >> m.depth >> act) || tag != "shape" ||
      m.inputs <= 0 || m.outputs <= 0 || m.width <= 0 || m.depth <= 0)
    throw std::runtime_error(path + ": bad shape line");
  m.activation = parse_activation(act);
  const std::uint64_t params = param_count_of(m.inputs, m.outputs, m.width, m.depth);
  if (params > static_cast<std::uint64_t>(std::numeric_limits<int>::max()))
    throw std::runtime_error(path + ": shape has too many parameters");
  auto to_eigen = [](const std::vector<double>& v) {
    return Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size())));
  };
  m.in_offset = to_eigen(read_vec(is, "in_offset", static_cast<std::uint64_t>(m.inputs), path));
  m.in_scale = to_eigen(read_vec(is, "in_scale", static_cast<std::uint64_t>(m.inputs), path));
  m.out_offset = to_eigen(read_vec(is, "out_offset", static_cast<std::uint64_t>(m.outputs), path));
  m.out_scale = to_eigen(read_vec(is, "out_scale", static_cast<std::uint64_t>(m.outputs), path));
  const std::vector<double> p = read_vec(is, "params", params, path);
  if (is >> tag) throw std::runtime_error(path + ": trailing data");
  // Only now, with every number read, allocate the layers.
  Model shape = make_model(m.inputs, m.outputs, m.width, m.depth, m.activation, 0);
  std::size_t k = 0;
  for (int l = 0; l <= m.depth; ++l) {
    Eigen::MatrixXd W = shape.weights[l];
    Eigen::VectorXd b = shape.biases[l];
    for (Eigen::Index r = 0; r < W.rows(); ++r)
      for (Eigen::Index c = 0; c < W.cols(); ++c) W(r, c) = p[k++];
    for (Eigen::Index r = 0; r < b.size(); ++r) b(r) = p[k++];
    m.weights.push_back(W);
    m.biases.push_back(b);
  }
  m.validate();
  return m;
}

}  // namespace fmp::train
