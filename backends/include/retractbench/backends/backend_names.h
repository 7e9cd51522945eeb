#pragma once
// The registered backends' names (backends/registry.cpp holds the one list; tissue.h's
// BackendNames() returns it), checked and joined for messages.
#include <string>

namespace rb {

bool IsBackendName(const std::string& name);
// The names for messages: "xpbd, simbody".
std::string BackendNamesText();

}  // namespace rb
