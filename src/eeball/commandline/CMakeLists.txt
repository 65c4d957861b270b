# The command-line style every program shares (CLI11, Debian libcli11-dev): one --help layout,
# one error message style, ranges checked, exit code 2 on a usage error.
find_package(CLI11 2.1 CONFIG REQUIRED)
add_library(eeball_commandline STATIC CommandLine.cpp)
target_link_libraries(eeball_commandline PUBLIC CLI11::CLI11)
# exported because eeball::process parses the processes' options with it (a static library's
# private dependency travels with the export)
eeball_export(eeball_commandline commandline)
