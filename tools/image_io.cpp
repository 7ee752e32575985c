#include "image_io.hpp"

#include <OpenImageIO/imageio.h>

namespace qtrace::io {
namespace fs = std::filesystem;

namespace {
void write_image(const fs::path& path, const OIIO::ImageSpec& spec, const void* pixels) {
  write_atomically(path, [&](const fs::path& temp) {
    auto out = OIIO::ImageOutput::create(temp.string());
    if (!out) throw OutputError(path.string() + ": no image writer for this extension (" + OIIO::geterror() + ")");
    if (!out->open(temp.string(), spec)) throw OutputError(path.string() + ": " + out->geterror());
    if (!out->write_image(spec.format, pixels)) throw OutputError(path.string() + ": " + out->geterror());
    if (!out->close()) throw OutputError(path.string() + ": " + out->geterror());
  });
}
}  // namespace

void write_png_rgba8(const fs::path& path, int width, int height, const std::vector<std::uint8_t>& rgba) {
  OIIO::ImageSpec spec(width, height, 4, OIIO::TypeDesc::UINT8);
  write_image(path, spec, rgba.data());
}

void write_exr(const fs::path& path, int width, int height, const std::vector<std::string>& channels,
               const std::vector<float>& data) {
  OIIO::ImageSpec spec(width, height, static_cast<int>(channels.size()), OIIO::TypeDesc::FLOAT);
  spec.channelnames = channels;
  spec.alpha_channel = -1;
  spec.z_channel = -1;
  for (std::size_t i = 0; i < channels.size(); ++i) {
    if (channels[i] == "A") spec.alpha_channel = static_cast<int>(i);
    if (channels[i] == "Z") spec.z_channel = static_cast<int>(i);
  }
  spec.attribute("compression", "zip");
  write_image(path, spec, data.data());
}

FloatImage read_float_image(const fs::path& path) {
  auto in = OIIO::ImageInput::open(path.string());
  if (!in) throw OutputError(path.string() + ": cannot read (" + OIIO::geterror() + ")");
  const auto& spec = in->spec();
  FloatImage img;
  img.width = spec.width;
  img.height = spec.height;
  img.channels = spec.channelnames;
  img.data.resize(std::size_t(spec.width) * spec.height * spec.nchannels);
  if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, img.data.data()))
    throw OutputError(path.string() + ": " + in->geterror());
  return img;
}

}  // namespace qtrace::io
