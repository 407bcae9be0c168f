# exabot_config: parameter values, tables and the one configuration error of every core.
# Middleware-free (no DDS, no YAML): the cores link it; the component runtime builds on it.
exabot_add_library(exabot_config SOURCES src/param_value.cpp)
