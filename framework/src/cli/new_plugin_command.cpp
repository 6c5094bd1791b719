// `softservo new-plugin KIND NAME DIR`: writes a ready-to-build plugin
// skeleton (CMakeLists.txt, NAME.cpp, README.md: scaffold/templates.hpp)
// that builds against the installed softservo package, loads, and passes
// `softservo conformance`.
#include "cli/commands.hpp"
#include "scaffold/templates.hpp"
#include "util/messages.hpp"

#include <filesystem>
#include <fstream>
#include <iostream>
#include <regex>

namespace softservo::host {

namespace {

// my_feat -> MyFeat
std::string class_name(const std::string& name) {
  std::string out;
  bool upper = true;
  for (char c : name) {
    if (c == '_') {
      upper = true;
      continue;
    }
    out += upper ? static_cast<char>(std::toupper(static_cast<unsigned char>(c))) : c;
    upper = false;
  }
  return out;
}

}  // namespace

int new_plugin_command(const std::string& kind, const std::string& name, const std::string& dir) {
  namespace fs = std::filesystem;
  const std::vector<scaffold::TemplateFile> templates = scaffold::files(kind);
  if (templates.empty()) {
    std::string known;
    for (const auto& k : scaffold::kinds()) known += (known.empty() ? "" : ", ") + k;
    print_error("unknown kind '" + kind + "' (" + known + ")");
    return kExitUsage;
  }
  // The name is the component name, the library name and a C identifier.
  if (!std::regex_match(name, std::regex("[a-z][a-z0-9_]*"))) {
    print_error("plugin name '" + name + "' must be lower case letters, digits and _, starting with a letter");
    return kExitUsage;
  }
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_empty(dir, ec)) {
    print_error(dir + " exists and is not empty; choose a new directory");
    return kExitUsage;
  }
  fs::create_directories(dir, ec);
  if (ec) {
    print_error("cannot create " + dir + ": " + ec.message());
    return kExitUsage;
  }
  const std::string cls = class_name(name);
  for (const auto& t : templates) {
    const fs::path file = fs::path(dir) / scaffold::substitute(t.path, name, cls, kind);
    if (file.has_parent_path()) fs::create_directories(file.parent_path(), ec);
    std::ofstream out(file);
    out << scaffold::substitute(t.text, name, cls, kind);
    if (!out) {
      print_error("cannot write " + file.string());
      return kExitUsage;
    }
  }
  std::cout << "wrote a " << kind << " plugin '" << name << "' in " << dir << "\n"
            << "  build:  cmake -S " << dir << " -B " << dir << "/build -DCMAKE_PREFIX_PATH=<softservo prefix>"
            << " && cmake --build " << dir << "/build\n"
            << "  test:   ctest --test-dir " << dir << "/build   (softservo conformance " << dir << "/build/" << name
            << ".so)\n";
  return kExitOk;
}

}  // namespace softservo::host
