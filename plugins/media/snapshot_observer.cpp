#include "snapshot_observer.hpp"

#include "output_path.hpp"

#include <softservo/error.hpp>
#include <softservo/settings.hpp>

#include <opencv2/imgcodecs.hpp>

#include <filesystem>
#include <system_error>

namespace softservo::media {

namespace {

struct SnapshotSettings {
  std::string dir;
  static const SettingsSpec<SnapshotSettings>& spec() {
    static const auto spec = [] {
      SettingsSpec<SnapshotSettings> s;
      s.field("dir", &SnapshotSettings::dir)
          .def(".")
          .doc("directory of first.png and last.png; relative to the run's output directory");
      return s;
    }();
    return spec;
  }
};

}  // namespace

std::vector<ParamSpec> SnapshotObserver::params() { return SnapshotSettings::spec().params(); }

SnapshotObserver::SnapshotObserver(const Context& ctx) {
  const auto s = ctx.params.as<SnapshotSettings>();
  if (s.dir.empty()) throw ConfigError("dir", "give a directory; \".\" is the run's output directory");
  dir_ = output_path(ctx, s.dir);
}

void SnapshotObserver::save(const ObserverView& view, const char* name) const {
  if (!view.overlay) return;
  std::error_code ec;
  std::filesystem::create_directories(dir_, ec);
  const std::string path = (std::filesystem::path(dir_) / name).string();
  if (ec) throw Error("cannot write " + path + ": " + ec.message());
  if (!cv::imwrite(path, *view.overlay)) throw Error("cannot write " + path);
}

}  // namespace softservo::media
