#include "app/cli/verbs.hpp"

int main(int argc, char** argv) { return raydar::cli::run(argc, argv); }
