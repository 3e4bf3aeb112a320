// vrsim: the command line of the model (contract.md). All the work is in tb/cli.cpp.
#include "tb/cli.h"

int main(int argc, char** argv) { return vr::runCli(argc, argv); }
