// The whole Hock-Schittkowski test set: the original twelve and the two extensions.
#pragma once
#include <tuple>

#include "hs_problems.hpp"
#include "hs_problems_a.hpp"
#include "hs_problems_b.hpp"

namespace hs {

using Original = std::tuple<HS6, HS7, HS14, HS32, HS39, HS40, HS71, HS77, HS78, HS79, HS100, HS111>;
using AllProblems = decltype(std::tuple_cat(std::declval<Original>(), std::declval<ListA>(), std::declval<ListB>()));

}  // namespace hs
