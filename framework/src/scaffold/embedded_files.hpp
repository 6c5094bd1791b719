// The skeleton templates (templates/ next to this header), embedded into the
// host at build time by cmake/EmbedFiles.cmake: the installed host needs no
// data files to write a skeleton.
#pragma once

#include <cstddef>

namespace softservo::host::scaffold {

struct EmbeddedFile {
  const char* path;  // relative to templates/, e.g. "feature/@NAME@.cpp"
  const unsigned char* data;
  std::size_t size;
};

// Sorted by path.
extern const EmbeddedFile kEmbeddedFiles[];
extern const std::size_t kEmbeddedFileCount;

}  // namespace softservo::host::scaffold
