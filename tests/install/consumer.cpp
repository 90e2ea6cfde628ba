// Install test: compiles and links against an installed algvor through find_package(algvor),
// using the same include spelling as in-tree code (installed under include/algvor/).
#include <algebra/bernstein/patch.hpp>

int main() {
    algvor::Patch p;
    static_cast<void>(p);
    return 0;
}
