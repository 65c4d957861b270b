# An out-of-tree project that uses the installed eeball package the way a team's framework would:
#   cmake -S test/consumer -B build-consumer -DCMAKE_PREFIX_PATH="<prefix>;<LCM's prefix>"
cmake_minimum_required(VERSION 3.24)
project(eeball_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)

find_package(eeball 0.7 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

add_executable(eeball_consumer main.cpp)
# eeball::perception registers its modules on its own (no whole-archive flags here)
target_link_libraries(eeball_consumer PRIVATE eeball::cnn eeball::perception eeball::image nlohmann_json::nlohmann_json)
target_compile_definitions(eeball_consumer PRIVATE EEBALL_DATA_DIR="${eeball_DATA_DIR}")
