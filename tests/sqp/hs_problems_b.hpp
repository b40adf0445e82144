// Hock-Schittkowski problems, extension b (see hs_problems.hpp for the format and sources).
#pragma once
#include "hs_problems.hpp"

namespace hs {

using ListB = std::tuple<>;

}  // namespace hs
