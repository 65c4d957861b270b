# Blackboard, module declarations, ModuleManager, TOML config, timing, data paths.
add_library(eeball_framework STATIC Config.cpp ModuleManager.cpp DataPaths.cpp)
target_include_directories(eeball_framework PUBLIC ${TOMLPP_INCLUDE_DIR})
# Config.cpp is the one translation unit that compiles toml++ (no shared toml++ at run time)
target_compile_definitions(eeball_framework PUBLIC TOML_HEADER_ONLY=0)
# the build tree's binaries fall back to the source tree's config/ (DataPaths.cpp)
target_compile_definitions(eeball_framework PRIVATE EEBALL_SOURCE_DATA_DIR="${PROJECT_SOURCE_DIR}"
                           EEBALL_INSTALL_DATADIR_RELATIVE="${EEBALL_INSTALL_DATADIR}")
eeball_export(eeball_framework framework)
