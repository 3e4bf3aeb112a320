// The unit tests' entry point. vr_tb links SystemC (the clocked engines), whose main() calls
// sc_main: the Catch2 session runs from there. No unit test elaborates a SystemC model (each
// SystemC testbench is its own process under ctest).
#define CATCH_CONFIG_RUNNER
#include <catch2/catch.hpp>

extern "C" int sc_main(int argc, char* argv[]);
int sc_main(int argc, char* argv[]) { return Catch::Session().run(argc, argv); }
