// vvrt: the composition root. Parses the command line and hands over to a command; owns nothing.
#include "vvrt/app/commands/cli.h"

int main(int argc, char** argv) { return vvrt::cli::run(argc, argv); }
