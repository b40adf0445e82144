// Links: fixed-size storage only.
#include <array>
#include <cstdint>

int main() {
  std::array<volatile std::uint32_t, 16> a{};
  for (std::uint32_t i = 0; i < a.size(); ++i) a[i] = i * i;
  return a[3] == 9u ? 0 : 1;
}
