// Where the host's own code was loaded from. The host runs inside the
// `softservo` program, a program that links libsoftservo-host, or a Python
// interpreter: its plugins (lib/softservo/plugins), its media module and its
// program (bin/softservo) are found next to the library, not next to
// whatever executable the process started as.
#pragma once

#include <string>

namespace softservo::host {

// The directory of the file holding this function: lib/ of the build tree
// or install prefix when the host is the shared library; the executable's
// directory when it was linked in statically (tests, tools). Empty when
// unknown.
std::string host_code_dir();

// The directory of the running executable, empty when unknown.
std::string executable_dir();

}  // namespace softservo::host
