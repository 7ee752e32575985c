#include "image_io.hpp"

#if QTRACE_IMAGE_IO
#include <OpenImageIO/imageio.h>
#endif

namespace qtrace::io {
namespace fs = std::filesystem;

namespace {
// What an image file holds, independent of the library that writes it.
struct ImageLayout {
  int width = 0, height = 0;
  std::vector<std::string> channels;  // {"R", "G", "B", "A"} for a PNG
  bool float32 = false;               // else 8 bits per channel
  const ImageAttributes* attributes = nullptr;
};

#if QTRACE_IMAGE_IO
OIIO::ImageSpec oiio_spec(const ImageLayout& l) {
  OIIO::ImageSpec spec(l.width, l.height, static_cast<int>(l.channels.size()),
                       l.float32 ? OIIO::TypeDesc::FLOAT : OIIO::TypeDesc::UINT8);
  if (!l.float32) return spec;
  spec.channelnames = l.channels;
  spec.alpha_channel = -1;
  spec.z_channel = -1;
  for (std::size_t i = 0; i < l.channels.size(); ++i) {
    if (l.channels[i] == "A") spec.alpha_channel = static_cast<int>(i);
    if (l.channels[i] == "Z") spec.z_channel = static_cast<int>(i);
  }
  spec.attribute("compression", "zip");
  // OpenImageIO stamps EXR files with the current time (capDate) unless DateTime is set; an empty
  // one keeps equal images equal files (tests/render/determinism_test.cpp compares their bytes).
  spec.attribute("DateTime", "");
  if (l.attributes)
    for (const auto& [name, value] : *l.attributes) spec.attribute(name, value);
  return spec;
}

void write_image(StagedOutputs& outputs, const fs::path& path, const ImageLayout& layout, const void* pixels) {
  const OIIO::ImageSpec spec = oiio_spec(layout);
  outputs.stage(path, [&](const fs::path& temp) {
    auto out = OIIO::ImageOutput::create(temp.string());
    if (!out) throw OutputError(path.string() + ": no image writer for this extension (" + OIIO::geterror() + ")");
    if (!out->open(temp.string(), spec)) throw OutputError(path.string() + ": " + out->geterror());
    if (!out->write_image(spec.format, pixels)) throw OutputError(path.string() + ": " + out->geterror());
    if (!out->close()) throw OutputError(path.string() + ": " + out->geterror());
  });
}
#else
// A build without OpenImageIO (cmake -DQTRACE_IMAGE_IO=OFF, tools/bundle.sh): the command line
// refuses image outputs before any work (image_files_available()); this is the last line.
[[noreturn]] void no_image_files(const fs::path& path) {
  throw OutputError(path.string() + ": " + std::string(kNoImageFiles));
}
void write_image(StagedOutputs&, const fs::path& path, const ImageLayout&, const void*) { no_image_files(path); }
#endif
}  // namespace

bool image_files_available() { return QTRACE_IMAGE_IO != 0; }

void write_png_rgba8(StagedOutputs& outputs, const fs::path& path, int width, int height,
                     const std::vector<std::uint8_t>& rgba) {
  write_image(outputs, path, {width, height, {"R", "G", "B", "A"}, false, nullptr}, rgba.data());
}

void write_png_rgba8(const fs::path& path, int width, int height, const std::vector<std::uint8_t>& rgba) {
  StagedOutputs outputs;
  write_png_rgba8(outputs, path, width, height, rgba);
  outputs.commit();
}

void write_exr(StagedOutputs& outputs, const fs::path& path, int width, int height,
               const std::vector<std::string>& channels, const std::vector<float>& data) {
  write_image(outputs, path, {width, height, channels, true, nullptr}, data.data());
}

void write_exr(StagedOutputs& outputs, const fs::path& path, int width, int height,
               const std::vector<std::string>& channels, const std::vector<float>& data,
               const ImageAttributes& attributes) {
  write_image(outputs, path, {width, height, channels, true, &attributes}, data.data());
}

void write_exr(const fs::path& path, int width, int height, const std::vector<std::string>& channels,
               const std::vector<float>& data) {
  StagedOutputs outputs;
  write_exr(outputs, path, width, height, channels, data);
  outputs.commit();
}

FloatImage read_float_image(const fs::path& path) {
#if QTRACE_IMAGE_IO
  auto in = OIIO::ImageInput::open(path.string());
  if (!in) throw OutputError(path.string() + ": cannot read (" + OIIO::geterror() + ")");
  const auto& spec = in->spec();
  FloatImage img;
  img.width = spec.width;
  img.height = spec.height;
  img.channels = spec.channelnames;
  for (const auto& a : spec.extra_attribs)
    if (a.type() == OIIO::TypeDesc::STRING) img.attributes.emplace_back(a.name().string(), a.get_string());
  img.data.resize(std::size_t(spec.width) * spec.height * spec.nchannels);
  if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, img.data.data()))
    throw OutputError(path.string() + ": " + in->geterror());
  return img;
#else
  no_image_files(path);
#endif
}

}  // namespace qtrace::io
