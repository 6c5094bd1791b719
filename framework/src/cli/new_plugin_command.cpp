// `softservo new-plugin KIND NAME DIR`: writes a ready-to-build plugin
// skeleton (CMakeLists.txt, NAME.cpp, README.md) that builds against the
// installed softservo package, loads, and passes `softservo conformance`.
#include "cli/commands.hpp"
#include "scaffold/templates.hpp"
#include "util/messages.hpp"

#include <filesystem>
#include <fstream>
#include <iostream>
#include <regex>

namespace softservo::host {

namespace {

std::string substitute(std::string text, const std::string& name, const std::string& cls) {
  for (const auto& [key, value] : {std::pair<std::string, std::string>{"@NAME@", name}, {"@CLASS@", cls}})
    for (std::size_t at = text.find(key); at != std::string::npos; at = text.find(key, at + value.size()))
      text.replace(at, key.size(), value);
  return text;
}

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
  const std::string source = scaffold::component_source(kind);
  if (source.empty()) {
    print_error("unknown kind '" + kind + "' (camera, tracker, feature, estimator, controller, robot)");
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
  const std::pair<std::string, std::string> files[] = {
      {"CMakeLists.txt", scaffold::cmake_lists()}, {name + ".cpp", source}, {"README.md", scaffold::readme(kind)}};
  for (const auto& [file, text] : files) {
    std::ofstream out(fs::path(dir) / file);
    out << substitute(text, name, cls);
    if (!out) {
      print_error("cannot write " + (fs::path(dir) / file).string());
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
