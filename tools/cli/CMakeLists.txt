# exabot_cli: the command-line layer every tool uses (CLI11 for flags and help, nlohmann::json
# for results): exit status 0 ok / 1 failed / 2 usage, checked number flags, and the shared
# flags that mean the same thing in every tool. See tools/README.md (flag glossary).
find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json 3 CONFIG REQUIRED)
exabot_add_library(exabot_cli
  SOURCES src/app.cpp src/flags.cpp src/shared_flags.cpp src/json.cpp src/param_aliases.cpp
  PUBLIC_LIBS CLI11::CLI11 nlohmann_json::nlohmann_json exabot_atomic_file)
