// Where a media observer writes a file: outputs belong with the run, so a
// relative path is relative to the run's output directory (Context::out_dir,
// `run --out`), or to the current directory when the run writes none.
// (Inputs, such as the `video` camera's file, are relative to the pipeline
// file instead.)
#pragma once

#include <softservo/component.hpp>

#include <string>

namespace softservo::media {

std::string output_path(const Context& ctx, const std::string& path);

}  // namespace softservo::media
