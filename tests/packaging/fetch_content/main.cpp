#include <dembreak/dembreak.hpp>

int main() {
  return dembreak::version_major == 0 ? 0 : 1;
}
