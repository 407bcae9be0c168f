# exabot_map: info, validate, plan, add-path, rename and dot on a map directory (issue 13). See README.md.
exabot_add_executable(exabot_map SOURCES exabot_map_main.cpp LIBS exabot_maps exabot_cli)
