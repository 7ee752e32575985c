#pragma once
// Image files through OpenImageIO: 8-bit PNG for pictures, 32-bit float EXR with named channels
// for data (depth, normals, AOVs). Both are written atomically (output_file.hpp). A build
// configured with -DQTRACE_IMAGE_IO=OFF has no image files (tools/bundle.sh): every function
// below then throws OutputError, and image_files_available() is false.
#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "output_file.hpp"

namespace qtrace::io {

// False in a build without image files; the reason, for messages:
bool image_files_available();
inline constexpr const char* kNoImageFiles =
    "this qtrace was built without image files (cmake -DQTRACE_IMAGE_IO=OFF); use a build with OpenImageIO";

// Interleaved 8-bit RGBA, row 0 at the top. With `outputs`, the file is staged there and written
// by its commit(); without, at once.
void write_png_rgba8(const std::filesystem::path& path, int width, int height, const std::vector<std::uint8_t>& rgba);
void write_png_rgba8(StagedOutputs& outputs, const std::filesystem::path& path, int width, int height,
                     const std::vector<std::uint8_t>& rgba);

// Interleaved float channels named `channels` (e.g. {"Z"} or {"R","G","B"}), row 0 at the top.
void write_exr(const std::filesystem::path& path, int width, int height, const std::vector<std::string>& channels,
               const std::vector<float>& data);
void write_exr(StagedOutputs& outputs, const std::filesystem::path& path, int width, int height,
               const std::vector<std::string>& channels, const std::vector<float>& data);

// Text metadata of an image file (EXR header attributes), as (name, value) pairs.
using ImageAttributes = std::vector<std::pair<std::string, std::string>>;
// The same with header attributes, e.g. {"qtrace:res", "16 5 16"}.
void write_exr(StagedOutputs& outputs, const std::filesystem::path& path, int width, int height,
               const std::vector<std::string>& channels, const std::vector<float>& data,
               const ImageAttributes& attributes);

struct FloatImage {
  int width = 0, height = 0;
  std::vector<std::string> channels;
  std::vector<float> data;  // interleaved
  ImageAttributes attributes;  // the file's string attributes
};
FloatImage read_float_image(const std::filesystem::path& path);

}  // namespace qtrace::io
