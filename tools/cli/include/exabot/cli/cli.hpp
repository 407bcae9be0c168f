// The tools' command-line layer in one include: App (exit statuses, help, usage errors),
// checked number flags, the shared flags and JSON results.
#pragma once

#include "exabot/cli/app.hpp"
#include "exabot/cli/errors.hpp"
#include "exabot/cli/json.hpp"
#include "exabot/cli/param_aliases.hpp"
#include "exabot/cli/flags.hpp"
#include "exabot/cli/shared_flags.hpp"
