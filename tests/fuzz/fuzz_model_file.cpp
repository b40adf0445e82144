// Fuzzes the model file reader (host_tools/train/model.hpp, load_model) through its path API:
// the input is written to a per-process scratch file. load_model reports bad files as
// std::runtime_error, and the validation it runs as std::invalid_argument ("invalid model");
// any other exception escapes and is a finding. A model that loads must save and load back
// exactly (the format promises %.17g round trips).
#include <cstddef>
#include <cstdint>
#include <stdexcept>

#include "fuzz_support.hpp"
#include "train/model.hpp"

using namespace fmp::train;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static fmp::fuzz::ScratchFile input(".model");
  static fmp::fuzz::ScratchFile resaved(".resaved.model");
  Model m;
  try {
    m = load_model(input.write(data, size));
  } catch (const std::runtime_error&) {
    return 0;
  } catch (const std::invalid_argument&) {
    return 0;
  }
  m.validate();  // throws (escapes) if load_model let an invalid model through
  FMP_FUZZ_CHECK(static_cast<int>(m.weights.size()) == m.depth + 1);
  save_model(m, resaved.path());
  const Model again = load_model(resaved.path());
  FMP_FUZZ_CHECK(again.inputs == m.inputs && again.outputs == m.outputs && again.width == m.width &&
                 again.depth == m.depth && again.activation == m.activation);
  FMP_FUZZ_CHECK(again.firmware_params() == m.firmware_params());
  FMP_FUZZ_CHECK(again.in_offset == m.in_offset && again.in_scale == m.in_scale);
  FMP_FUZZ_CHECK(again.out_offset == m.out_offset && again.out_scale == m.out_scale);
  (void)m.predict_one(Eigen::VectorXd::Zero(m.inputs));
  return 0;
}
