// The one Catch2 main for every algvor test executable (compiled once into the static
// library algvor_catch_main). Test files include <catch2/catch.hpp> and define no main.
#define CATCH_CONFIG_MAIN
#include <catch2/catch.hpp>
