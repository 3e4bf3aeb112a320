// The unit tests' entry point. vr_tb links SystemC (the clocked engines), whose library
// references sc_main: it runs the same Catch2 session. No unit test elaborates a SystemC
// model (each SystemC testbench is its own process under ctest).
#define CATCH_CONFIG_RUNNER
#include <catch2/catch.hpp>

extern "C" int sc_main(int argc, char* argv[]);
int sc_main(int argc, char* argv[]) { return Catch::Session().run(argc, argv); }

int main(int argc, char* argv[]) { return sc_main(argc, argv); }
