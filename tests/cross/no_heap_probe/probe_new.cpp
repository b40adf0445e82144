// Must NOT link: operator new (as std::vector, std::string, std::function... would use).
#include <cstdint>

std::uint32_t* volatile sink;

int main() {
  sink = new std::uint32_t[16];
  return sink != nullptr ? 0 : 1;
}
