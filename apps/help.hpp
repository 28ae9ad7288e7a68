// The option list that `pltrack COMMAND --help` prints after the usage line:
// every option of the command, what it does, and its default.
#pragma once

#include <string_view>

namespace pltrack::cli {

// Empty for a command without options.
std::string_view command_options(std::string_view command);

// "pltrack 0.1.0" (the project's version, from CMake).
std::string_view version_line();

}  // namespace pltrack::cli
