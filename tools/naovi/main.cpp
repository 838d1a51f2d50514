// naovi: NaoVi's command-line tools (colour tables, classification, rendering, detection). Each
// subcommand is its own file in this folder.
#include "cli.h"

int main(int argc, char** argv) { return naokit::cli::runMain("naovi", argc, argv); }
