// naomo: NaoMo's command-line tools (kinematics: fk, ik, com, camera, dh). Each subcommand is its own
// file in this folder.
#include "cli.h"

int main(int argc, char** argv) { return naokit::cli::runMain("naomo", argc, argv); }
