#pragma once
// The files of components/foxglove_bridge/web/, embedded at configure time (CMakeLists.txt
// generates web_files.cpp): "/index.html" -> its Content-Type and bytes. With no file there,
// "/index.html" is a one-line placeholder.
#include <map>
#include <string>

#include "exabot/foxglove_bridge/server.hpp"

namespace exabot::foxglove_bridge {

std::map<std::string, HttpFile> embedded_web_files();

}  // namespace exabot::foxglove_bridge
