#include "cli/media.hpp"

#include "media/media_module.hpp"
#include "softservo/error.hpp"
#include "util/library_dir.hpp"

#include <algorithm>
#include <filesystem>

#include <dlfcn.h>

namespace softservo::host::media {

namespace {

namespace fs = std::filesystem;

// dlerror() may quote a file's bytes: one printable line.
std::string printable(const char* text) {
  std::string s = text ? text : "unknown error";
  std::replace_if(
      s.begin(), s.end(), [](char c) { return static_cast<unsigned char>(c) < 0x20 || c == 0x7f; }, '?');
  return s;
}

const MediaEntryPoints& entry_points() {
  static const MediaEntryPoints* api = [] {
    // Next to libsoftservo-host in lib/, or in lib/ beside the bin/ of an
    // executable the host is linked into.
    std::error_code ec;
    std::string path = (fs::path(host_code_dir()) / "libsoftservo-media.so").string();
    if (!fs::is_regular_file(path, ec))
      path = (fs::path(executable_dir()).parent_path() / "lib" / "libsoftservo-media.so").string();
    void* handle = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);  // never closed: see media.hpp
    if (!handle) throw Error("cannot load the media module (images, videos, windows): " + printable(::dlerror()));
    using Entry = const MediaEntryPoints* (*)();
    auto entry = reinterpret_cast<Entry>(::dlsym(handle, "softservo_media_entry_points"));
    if (!entry) throw Error("cannot load the media module " + path + ": no softservo_media_entry_points");
    const MediaEntryPoints* e = entry();
    if (!e || e->version != kMediaVersion)
      throw Error("the media module " + path + " is from another build of softservo (version " +
                  std::to_string(e ? e->version : -1) + ", expected " + std::to_string(kMediaVersion) + ")");
    return e;
  }();
  return *api;
}

}  // namespace

std::unique_ptr<CycleObserver> video_observer(const PipelineConfig& cfg, const std::string& path) {
  return std::unique_ptr<CycleObserver>(entry_points().video(cfg, path));
}

std::unique_ptr<CycleObserver> snapshot_observer(const PipelineConfig& cfg, const std::string& dir) {
  return std::unique_ptr<CycleObserver>(entry_points().snapshot(cfg, dir));
}

std::unique_ptr<CycleObserver> record_observer(const std::string& dir) {
  return std::unique_ptr<CycleObserver>(entry_points().record(dir));
}

std::unique_ptr<CycleObserver> display_observer(const PipelineConfig& cfg) {
  return std::unique_ptr<CycleObserver>(entry_points().display(cfg));
}

std::optional<std::string> pick_initial_points_in_window(const PipelineConfig& cfg, Pipeline& p) {
  std::string picked;
  if (!entry_points().pick(cfg, p, picked)) return std::nullopt;
  return picked;
}

}  // namespace softservo::host::media
