// Must NOT link: a C heap allocation.
#include <cstdlib>

void* volatile sink;

int main() {
  sink = std::malloc(64);
  return sink != nullptr ? 0 : 1;
}
