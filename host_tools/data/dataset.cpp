#include "data/dataset.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <nanoflann.hpp>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "common/csv.hpp"
#include "data/npy.hpp"

namespace fmp::data {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::uint64_t splitmix(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

Pair scaled(const Pair& x, const Weights& w) {
  Pair q;
  for (int d = 0; d < 4; ++d) q[d] = x[d] * std::sqrt(w[d]);
  return q;
}

void simulate_into(Dataset& ds, std::size_t i, const robot::Model& robot) {
  const Pair& x = ds.inputs[i];
  const auto r = sim::step(robot.params, x[0], x[1], x[2], x[3]);
  ds.status[i] = static_cast<std::uint8_t>(r.status);
  ds.next[i] = r.status == sim::StepStatus::valid ? Apex{r.dx, r.y1, r.xd1} : Apex{kNaN, kNaN, kNaN};
}

std::string hex64(std::uint64_t v) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(v));
  return buf;
}
}  // namespace

double uniform01(std::uint64_t seed, std::uint64_t index, unsigned coord) {
  const std::uint64_t h = splitmix(splitmix(seed ^ 0x5851f42d4c957f2dULL) + index * 4 + coord);
  return static_cast<double>(h >> 11) * 0x1.0p-53;
}

Pair uniform_pair(const robot::Model& robot, std::uint64_t seed, std::uint64_t index) {
  const double lo[4] = {robot.y.lo, robot.xd.lo, robot.alpha.lo, robot.dL.lo};
  const double hi[4] = {robot.y.hi, robot.xd.hi, robot.alpha.hi, robot.dL.hi};
  Pair p;
  for (unsigned d = 0; d < 4; ++d) p[d] = lo[d] + (hi[d] - lo[d]) * uniform01(seed, index, d);
  return p;
}

std::array<std::size_t, sim::kStepStatusCount> Dataset::counts() const {
  std::array<std::size_t, sim::kStepStatusCount> c{};
  for (auto s : status) ++c[s];
  return c;
}

std::string Dataset::hash() const {
  std::uint64_t h = fnv1a(inputs.data(), inputs.size() * sizeof(Pair));
  h = fnv1a(status.data(), status.size(), h);
  h = fnv1a(next.data(), next.size() * sizeof(Apex), h);
  h = fnv1a(margin.data(), margin.size() * sizeof(double), h);
  return hex64(h);
}

Dataset sample_uniform(std::size_t n, std::uint64_t seed, const robot::Model& robot, unsigned threads) {
  Dataset ds;
  ds.seed = seed;
  ds.uniform_count = n;
  ds.inputs.resize(n);
  ds.status.resize(n);
  ds.next.resize(n);
  host::parallel_for(n, threads, [&](std::size_t i) {
    ds.inputs[i] = uniform_pair(robot, seed, i);
    simulate_into(ds, i, robot);
  });
  return ds;
}

// ---- k-d tree over one class, in coordinates scaled by sqrt(W) so the metric is Euclidean.
struct ClassDistance::Impl {
  struct Cloud {
    std::vector<Pair> pts;
    std::size_t kdtree_get_point_count() const { return pts.size(); }
    double kdtree_get_pt(std::size_t i, std::size_t d) const { return pts[i][d]; }
    template <class BBox>
    bool kdtree_get_bbox(BBox&) const { return false; }
  };
  using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, Cloud>, Cloud, 4>;
  Cloud cloud;
  std::unique_ptr<Tree> tree;
  Weights weights;
};

ClassDistance::ClassDistance(const std::vector<Pair>& points, const Weights& weights) : impl_(new Impl) {
  impl_->weights = weights;
  impl_->cloud.pts.reserve(points.size());
  for (const auto& p : points) impl_->cloud.pts.push_back(scaled(p, weights));
  if (!points.empty()) {
    impl_->tree = std::make_unique<Impl::Tree>(4, impl_->cloud, nanoflann::KDTreeSingleIndexAdaptorParams(16));
    impl_->tree->buildIndex();
  }
}

ClassDistance::~ClassDistance() { delete impl_; }

double ClassDistance::distance(const Pair& x, std::size_t* nearest) const {
  if (!impl_->tree) return std::numeric_limits<double>::infinity();
  const Pair q = scaled(x, impl_->weights);
  std::size_t idx = 0;
  double d2 = 0;
  nanoflann::KNNResultSet<double> rs(1);
  rs.init(&idx, &d2);
  impl_->tree->findNeighbors(rs, q.data(), nanoflann::SearchParams());
  if (nearest) *nearest = idx;
  return std::sqrt(d2);
}

void label_margins(Dataset& ds, const Weights& weights, unsigned threads) {
  std::vector<Pair> valid, invalid;
  for (std::size_t i = 0; i < ds.size(); ++i) (ds.valid(i) ? valid : invalid).push_back(ds.inputs[i]);
  const ClassDistance to_valid(valid, weights), to_invalid(invalid, weights);
  ds.margin.assign(ds.size(), 0.0);
  // b = d(V^c) - d(V): a valid sample is at distance 0 from V, an invalid one from V^c.
  host::parallel_for(ds.size(), threads, [&](std::size_t i) {
    ds.margin[i] = ds.valid(i) ? to_invalid.distance(ds.inputs[i]) : -to_valid.distance(ds.inputs[i]);
  });
}

void add_boundary_samples(Dataset& ds, std::size_t budget, int bisections, const robot::Model& robot,
                          unsigned threads) {
  if (budget == 0) return;
  if (bisections < 1) throw std::invalid_argument("bisections must be >= 1");
  const std::size_t segments_total = budget / static_cast<std::size_t>(bisections);
  // Two rounds: the second sees the boundary points of the first, so its segments are shorter
  // and its points land where the first round left the boundary coarse.
  const int rounds = 2;
  std::size_t done_segments = 0;
  for (int round = 0; round < rounds; ++round) {
    const std::size_t segs = round + 1 == rounds ? segments_total - done_segments : segments_total / rounds;
    std::vector<Pair> valid, invalid;
    std::vector<std::size_t> valid_idx, invalid_idx;
    for (std::size_t i = 0; i < ds.size(); ++i) {
      if (ds.valid(i)) valid.push_back(ds.inputs[i]), valid_idx.push_back(i);
      else invalid.push_back(ds.inputs[i]), invalid_idx.push_back(i);
    }
    if (valid.empty() || invalid.empty()) return;
    const ClassDistance to_valid(valid, robot.margin_weights), to_invalid(invalid, robot.margin_weights);
    const std::size_t base = ds.size();
    const std::size_t add = segs * static_cast<std::size_t>(bisections);
    ds.inputs.resize(base + add);
    ds.status.resize(base + add);
    ds.next.resize(base + add);
    host::parallel_for(segs, threads, [&](std::size_t s) {
      // Anchor: a deterministic pseudo-random existing sample, alternating the classes.
      const std::uint64_t key = ds.seed * 1315423911ULL + 7919ULL * static_cast<std::uint64_t>(round);
      const bool from_valid = (s % 2) == 0;
      const auto& pool = from_valid ? valid : invalid;
      const std::size_t a = static_cast<std::size_t>(uniform01(key, s, 0) * static_cast<double>(pool.size()));
      Pair in = pool[std::min(a, pool.size() - 1)];
      std::size_t j = 0;
      (from_valid ? to_invalid : to_valid).distance(in, &j);
      Pair out = (from_valid ? invalid : valid)[j];
      // Bisection keeps `in` on the anchor's side and `out` on the other.
      for (int b = 0; b < bisections; ++b) {
        Pair mid;
        for (int d = 0; d < 4; ++d) mid[d] = 0.5 * (in[d] + out[d]);
        const std::size_t slot = base + s * static_cast<std::size_t>(bisections) + static_cast<std::size_t>(b);
        ds.inputs[slot] = mid;
        simulate_into(ds, slot, robot);
        const bool mid_valid = ds.valid(slot);
        (mid_valid == from_valid ? in : out) = mid;
      }
    });
    done_segments += segs;
    ds.adaptive_count += add;
  }
}

std::size_t add_anchored_samples(Dataset& ds, const std::vector<Pair>& anchors, int bisections,
                                 const robot::Model& robot, unsigned threads) {
  if (bisections < 0) throw std::invalid_argument("bisections must be >= 0");
  if (anchors.empty()) return 0;
  std::vector<Pair> valid, invalid;
  for (std::size_t i = 0; i < ds.size(); ++i) (ds.valid(i) ? valid : invalid).push_back(ds.inputs[i]);
  const ClassDistance to_valid(valid, robot.margin_weights), to_invalid(invalid, robot.margin_weights);
  const std::size_t base = ds.size(), per = 1 + static_cast<std::size_t>(bisections);
  const std::size_t add = anchors.size() * per;
  ds.inputs.resize(base + add);
  ds.status.resize(base + add);
  ds.next.resize(base + add);
  host::parallel_for(anchors.size(), threads, [&](std::size_t a) {
    const std::size_t first = base + a * per;
    ds.inputs[first] = anchors[a];
    simulate_into(ds, first, robot);
    const bool from_valid = ds.valid(first);
    const auto& other = from_valid ? invalid : valid;
    if (other.empty()) {  // nothing to bisect towards: repeat the anchor's neighbourhood
      for (std::size_t b = 1; b < per; ++b) {
        ds.inputs[first + b] = anchors[a];
        simulate_into(ds, first + b, robot);
      }
      return;
    }
    std::size_t j = 0;
    (from_valid ? to_invalid : to_valid).distance(anchors[a], &j);
    Pair in = anchors[a], out = other[j];
    for (std::size_t b = 1; b < per; ++b) {
      Pair mid;
      for (int d = 0; d < 4; ++d) mid[d] = 0.5 * (in[d] + out[d]);
      ds.inputs[first + b] = mid;
      simulate_into(ds, first + b, robot);
      (ds.valid(first + b) == from_valid ? in : out) = mid;
    }
  });
  std::size_t failed = 0;
  for (std::size_t a = 0; a < anchors.size(); ++a) failed += !ds.valid(base + a * per);
  ds.adaptive_count += add;
  ds.planned_count += add;
  return failed;
}

// ---- storage
void save_dataset(const std::string& dir, const Dataset& ds, const robot::Description& description) {
  const robot::Model robot = robot::nondimensional(description);
  const sim::Params& params = robot.params;
  std::filesystem::create_directories(dir);
  const std::size_t n = ds.size();
  write_npy(dir + "/inputs.npy", ds.inputs.data()->data(), n, 4);
  write_npy(dir + "/status.npy", ds.status.data(), n);
  write_npy(dir + "/next_apex.npy", ds.next.data()->data(), n, 3);
  if (!ds.margin.empty()) write_npy(dir + "/margin.npy", ds.margin.data(), n, 1);
  nlohmann::ordered_json j;
  j["format"] = "fmp-dataset-1";
  j["project_version"] = FMP_VERSION;
  j["rows"] = n;
  j["seed"] = ds.seed;
  j["uniform_count"] = ds.uniform_count;
  j["adaptive_count"] = ds.adaptive_count;
  j["planned_count"] = ds.planned_count;
  j["labelled"] = !ds.margin.empty();
  j["hash"] = ds.hash();
  j["robot"] = {{"name", description.name}, {"hash", "fnv1a64:" + robot::hash_hex(description.hash)}};
  j["box"] = {{"y", {robot.y.lo, robot.y.hi}}, {"xd", {robot.xd.lo, robot.xd.hi}},
              {"alpha", {robot.alpha.lo, robot.alpha.hi}}, {"dL", {robot.dL.lo, robot.dL.hi}}};
  j["model"] = {{"stiffness", params.stiffness}, {"damping_ratio", params.damping_ratio},
                {"friction", params.friction}, {"stance_timeout", params.stance_timeout}, {"rel_tol", params.rel_tol}, {"abs_tol", params.abs_tol},
                {"actuator", params.actuator == sim::ActuatorProfile::step ? "step" : "ramp"}};
  j["margin_weights"] = robot.margin_weights;
  nlohmann::ordered_json counts;
  const auto c = ds.counts();
  for (int s = 0; s < sim::kStepStatusCount; ++s) counts[sim::to_string(static_cast<sim::StepStatus>(s))] = c[s];
  j["counts"] = counts;
  std::ofstream f(dir + "/dataset.json");
  f << j.dump(2) << '\n';
  if (!f) throw std::runtime_error(dir + "/dataset.json: write error");
}

Dataset load_dataset(const std::string& dir) {
  const std::string meta_path = dir + "/dataset.json";
  std::ifstream f(meta_path);
  if (!f) throw std::runtime_error(meta_path + ": cannot open (not a dataset directory?)");
  nlohmann::json j;
  try {
    f >> j;
  } catch (const std::exception& e) {
    throw std::runtime_error(meta_path + ": not valid JSON: " + e.what());
  }
  if (j.value("format", "") != "fmp-dataset-1")
    throw std::runtime_error(meta_path + ": field 'format' must be 'fmp-dataset-1'");
  Dataset ds;
  std::size_t rows = 0;
  try {
    rows = j.at("rows").get<std::size_t>();
    ds.seed = j.at("seed").get<std::uint64_t>();
    ds.uniform_count = j.at("uniform_count").get<std::size_t>();
    ds.adaptive_count = j.at("adaptive_count").get<std::size_t>();
    ds.planned_count = j.value("planned_count", std::size_t{0});  // absent in datasets before issue 15
    if (ds.planned_count > ds.adaptive_count) throw std::runtime_error("planned_count exceeds adaptive_count");
  } catch (const std::exception& e) {
    throw std::runtime_error(meta_path + ": " + e.what());
  }
  const auto in = read_npy_f8(dir + "/inputs.npy", 4, rows);
  ds.status = read_npy_u1(dir + "/status.npy", rows);
  const auto nx = read_npy_f8(dir + "/next_apex.npy", 3, rows);
  ds.inputs.resize(rows);
  ds.next.resize(rows);
  std::copy(in.begin(), in.end(), ds.inputs.data()->data());
  std::copy(nx.begin(), nx.end(), ds.next.data()->data());
  for (std::size_t i = 0; i < rows; ++i)
    if (ds.status[i] >= sim::kStepStatusCount)
      throw std::runtime_error(dir + "/status.npy: row " + std::to_string(i) + " has unknown status " +
                               std::to_string(int(ds.status[i])));
  if (j.value("labelled", false)) ds.margin = read_npy_f8(dir + "/margin.npy", 1, rows);
  const std::string want = j.value("hash", "");
  if (ds.hash() != want)
    throw std::runtime_error(dir + ": data hash " + ds.hash() + " does not match dataset.json's " + want +
                             " (files from different datasets, or modified)");
  return ds;
}

}  // namespace fmp::data
