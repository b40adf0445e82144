// Training data for the learned models (spec §6, paper §III): state-action samples of the box,
// each simulated one step, with failure-margin labels from two k-d trees.
//
// Determinism: sample i of a uniform draw depends only on (seed, i), and every parallel loop
// writes into per-index slots, so the data are identical for any thread count.
#pragma once
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "robot/description.hpp"
#include "sim/aslip.hpp"

namespace fmp::data {

using Pair = std::array<double, 4>;   // (y, xd, alpha, dL)
using Apex = std::array<double, 3>;   // (dx, y', xd')

// Every sampling function takes the robot (robot::Model): its simulator parameters, its
// state-action box, and the margin's weighted norm W (the paper's: diag(6.25, 0.25, 0.309, 2.5)).
using Weights = std::array<double, 4>;

struct Dataset {
  std::vector<Pair> inputs;
  std::vector<std::uint8_t> status;  // sim::StepStatus values
  std::vector<Apex> next;            // NaN for invalid samples
  std::vector<double> margin;        // signed distance labels (empty until labelled)
  std::uint64_t seed = 0;
  std::size_t uniform_count = 0;     // the first uniform_count samples are uniform
  std::size_t adaptive_count = 0;    // the rest were placed near the boundary
  std::size_t planned_count = 0;     // of those, how many by planner-driven aggregation

  std::size_t size() const { return inputs.size(); }
  bool valid(std::size_t i) const { return status[i] == static_cast<std::uint8_t>(sim::StepStatus::valid); }
  std::array<std::size_t, sim::kStepStatusCount> counts() const;
  // FNV-1a over inputs, status, next and margin: the data hash recorded in model provenance.
  std::string hash() const;
};

// Uniform deterministic draw in [0, 1) for (seed, index, coordinate).
double uniform01(std::uint64_t seed, std::uint64_t index, unsigned coord);
// Sample i of the uniform draw of the robot's box with this seed.
Pair uniform_pair(const robot::Model& robot, std::uint64_t seed, std::uint64_t index);

// n uniform samples of the box, simulated.
Dataset sample_uniform(std::size_t n, std::uint64_t seed, const robot::Model& robot, unsigned threads);

// Adds `budget` simulated samples near the valid/invalid boundary: segments from anchor
// samples to their nearest opposite-class neighbour (weighted norm) are bisected
// `bisections` times; every midpoint simulated is kept.
void add_boundary_samples(Dataset& ds, std::size_t budget, int bisections, const robot::Model& robot,
                          unsigned threads);

// Planner-driven aggregation (issue 15): every anchor (a state-action pair a plan used) is
// simulated, then the segment from it to its nearest opposite-class sample is bisected
// `bisections` times; all 1 + bisections points per anchor are kept. Returns the number of
// anchors that failed in simulation.
std::size_t add_anchored_samples(Dataset& ds, const std::vector<Pair>& anchors, int bisections,
                                 const robot::Model& robot, unsigned threads);

// Signed distance of each sample to the other class (positive valid), weighted norm.
void label_margins(Dataset& ds, const Weights& weights, unsigned threads);

// Nearest-neighbour distances to one class, in the weighted norm, via a k-d tree (nanoflann).
class ClassDistance {
 public:
  ClassDistance(const std::vector<Pair>& points, const Weights& weights);
  ~ClassDistance();
  ClassDistance(const ClassDistance&) = delete;
  ClassDistance& operator=(const ClassDistance&) = delete;
  // Distance from x to the nearest point of the class (infinity if the class is empty);
  // `nearest` receives that point's index.
  double distance(const Pair& x, std::size_t* nearest = nullptr) const;

 private:
  struct Impl;
  Impl* impl_;
};

// Storage: DIR/inputs.npy (n,4) f8, status.npy (n,) u1, next_apex.npy (n,3) f8,
// margin.npy (n,) f8 when labelled, and DIR/dataset.json with the seed, the robot (its name,
// description hash, box, model parameters, margin weights), counts per status, hash and
// project version. Loading refuses truncated or mismatched files.
void save_dataset(const std::string& dir, const Dataset& ds, const robot::Description& robot);
Dataset load_dataset(const std::string& dir);

}  // namespace fmp::data
