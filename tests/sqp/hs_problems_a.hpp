// Hock-Schittkowski problems, extension a (see hs_problems.hpp for the format and sources).
#pragma once
#include "hs_problems.hpp"

namespace hs {

using ListA = std::tuple<>;

}  // namespace hs
