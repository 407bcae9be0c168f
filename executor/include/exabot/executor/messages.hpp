#pragma once
// Type support of every message in idl/ (generated at build time from the IDL files).
#include "exabot/executor/context.hpp"
#include <exabot/message_traits.hpp>
