// The skeletons `softservo new-plugin KIND NAME DIR` writes: one small
// working component per kind (it builds, loads and passes `softservo
// conformance` as written), meant to be edited into the author's own.
//
// They are real files under templates/: templates/common/ holds what every
// skeleton has (CMakeLists.txt, README.md), templates/<kind>/ what that
// kind's has (its @NAME@.cpp), <kind> being the name of a row of
// softservo/kinds.hpp that says `scaffold`. Placeholders, in file names and
// contents alike: @NAME@ (the component and library name), @CLASS@ (its C++
// class) and @KIND@ (the kind's name).
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace softservo::host::scaffold {

// The names of the kinds new-plugin writes a skeleton of, in the kinds
// table's order.
std::vector<std::string> kinds();

struct TemplateFile {
  std::string path;  // relative to the skeleton's directory, placeholders in
  std::string text;
};

// The files of the skeleton of `kind` (the common ones, then the kind's
// own), or none for a kind without a skeleton.
std::vector<TemplateFile> files(std::string_view kind);

// `text` with @NAME@, @CLASS@ and @KIND@ replaced.
std::string substitute(std::string text, const std::string& name, const std::string& cls, const std::string& kind);

}  // namespace softservo::host::scaffold
