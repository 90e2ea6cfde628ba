// The `algvor` command line (FORMATS.md): exit 0 done, 2 bad usage or input, 1 internal failure.
#include "src/cli/demo.hpp"

#include <cstring>
#include <exception>
#include <iostream>
#include <string>

namespace {

void usage(std::ostream& os) {
    os << "usage: algvor demo        certified bounds, splits and root isolation on a box\n"
          "       algvor --version\n"
          "(diagram, random and verify arrive with the diagram pipeline)\n";
}

} // namespace

int main(int argc, char** argv) {
    if (argc < 2) {
        usage(std::cerr);
        return 2;
    }
    const std::string cmd = argv[1];
    try {
        if (cmd == "demo" && argc == 2) return algvor::cli::run_demo(std::cout);
        if (cmd == "--version" && argc == 2) {
            std::cout << "algvor " << ALGVOR_VERSION << "\n";
            return 0;
        }
        if (cmd == "-h" || cmd == "--help" || cmd == "help") {
            usage(std::cout);
            return 0;
        }
        std::cerr << "algvor: error: unknown command or arguments: " << cmd << "\n";
        usage(std::cerr);
        return 2;
    } catch (const std::exception& e) {
        std::cerr << "algvor: internal error: " << e.what() << "\n";
        return 1;
    }
}
