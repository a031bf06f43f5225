// The pgt executable: pgt_main (main.cpp) is the dispatcher and its one catch, shared with the tests.
#include <string>
#include <vector>

#include "evaluation/cli/commands.h"

int main(int argc, char** argv) { return pgt::eval::pgt_main(std::vector<std::string>(argv + 1, argv + argc)); }
