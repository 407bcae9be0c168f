#pragma once
// Parameters are declared once, in the component's constructor (one at a time with
// Context::declare, or a core's whole table with Context::declare_table), with type, default,
// range, unit and description; the value comes from the composition YAML, a profile or `--set`,
// is checked against the declaration and returned typed. Unknown keys (given but never
// declared) are rejected after construction. Nothing is clamped or rewritten silently.
// The value and declaration types are the middleware-free ones of exabot_config.
#include "exabot/config/param_value.hpp"
