// A PNG writer for the conformance kit's synthetic frame folder: 8-bit BGR
// images stored uncompressed (zlib "stored" blocks). Not cv::imwrite: the
// kit is linked into the host, and opencv_imgcodecs pulls in ~120 libraries
// (GDAL among them) that every `softservo` start paid for before main().
#pragma once

#include <opencv2/core/mat.hpp>

#include <string>

namespace softservo::conformance::detail {

// false when the file cannot be written completely.
bool write_png(const std::string& path, const cv::Mat& bgr);

}  // namespace softservo::conformance::detail
