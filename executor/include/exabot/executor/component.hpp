#pragma once
// Everything a component needs: include this and messages.hpp.
#include "exabot/executor/context.hpp"
#include "exabot/executor/messages.hpp"
