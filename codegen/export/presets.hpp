// Built-in exports that do not need the real data: the tiny test networks of tests/mlp and
// the placeholder models of firmware/models (until the pipeline's real models replace them).
#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "train/model.hpp"

namespace fmp::codegen {

struct GeneratedFile {
  std::string path;  // relative to the repository root
  std::string text;
};

// FNV-1a 64 of the raw bytes of the doubles, as 16 hex digits (a data fingerprint).
std::string fnv1a64_hex(const Eigen::MatrixXd& M);

// Seeded synthetic smooth data on the aSLIP state-action box (spec §2):
// X rows (y, xd, alpha, dL); return_map: Y rows (dx, y1, xd1); margin: Y one column.
void synthetic_data(Eigen::Index n, std::uint64_t seed, bool margin, Eigen::MatrixXd& X,
                    Eigen::MatrixXd& Y);

// tests/mlp/generated/fmp_test_models/{tiny_tanh,tiny_relu}.hpp (4->8->8->3).
std::vector<GeneratedFile> make_test_models(const std::string& regenerate_command,
                                            const std::string& project_version);
// firmware/models/fmp/models/{return_map,failure_margin}.hpp, 4->64->64->3 and 4->64->64->1,
// marked PLACEHOLDER in their provenance.
std::vector<GeneratedFile> make_placeholder_models(const std::string& regenerate_command,
                                                   const std::string& project_version);

}  // namespace fmp::codegen
