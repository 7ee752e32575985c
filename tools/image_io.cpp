#include "image_io.hpp"

#include <OpenImageIO/imageio.h>

namespace qtrace::io {
namespace fs = std::filesystem;

namespace {
void write_image(StagedOutputs& outputs, const fs::path& path, const OIIO::ImageSpec& spec, const void* pixels) {
  outputs.stage(path, [&](const fs::path& temp) {
    auto out = OIIO::ImageOutput::create(temp.string());
    if (!out) throw OutputError(path.string() + ": no image writer for this extension (" + OIIO::geterror() + ")");
    if (!out->open(temp.string(), spec)) throw OutputError(path.string() + ": " + out->geterror());
    if (!out->write_image(spec.format, pixels)) throw OutputError(path.string() + ": " + out->geterror());
    if (!out->close()) throw OutputError(path.string() + ": " + out->geterror());
  });
}

OIIO::ImageSpec exr_spec(int width, int height, const std::vector<std::string>& channels) {
  OIIO::ImageSpec spec(width, height, static_cast<int>(channels.size()), OIIO::TypeDesc::FLOAT);
  spec.channelnames = channels;
  spec.alpha_channel = -1;
  spec.z_channel = -1;
  for (std::size_t i = 0; i < channels.size(); ++i) {
    if (channels[i] == "A") spec.alpha_channel = static_cast<int>(i);
    if (channels[i] == "Z") spec.z_channel = static_cast<int>(i);
  }
  spec.attribute("compression", "zip");
  // OpenImageIO stamps EXR files with the current time (capDate) unless DateTime is set; an empty
  // one keeps equal images equal files (tests/render/determinism_test.cpp compares their bytes).
  spec.attribute("DateTime", "");
  return spec;
}
}  // namespace

void write_png_rgba8(StagedOutputs& outputs, const fs::path& path, int width, int height,
                     const std::vector<std::uint8_t>& rgba) {
  write_image(outputs, path, OIIO::ImageSpec(width, height, 4, OIIO::TypeDesc::UINT8), rgba.data());
}

void write_png_rgba8(const fs::path& path, int width, int height, const std::vector<std::uint8_t>& rgba) {
  StagedOutputs outputs;
  write_png_rgba8(outputs, path, width, height, rgba);
  outputs.commit();
}

void write_exr(StagedOutputs& outputs, const fs::path& path, int width, int height,
               const std::vector<std::string>& channels, const std::vector<float>& data) {
  write_image(outputs, path, exr_spec(width, height, channels), data.data());
}

void write_exr(StagedOutputs& outputs, const fs::path& path, int width, int height,
               const std::vector<std::string>& channels, const std::vector<float>& data,
               const ImageAttributes& attributes) {
  OIIO::ImageSpec spec = exr_spec(width, height, channels);
  for (const auto& [name, value] : attributes) spec.attribute(name, value);
  write_image(outputs, path, spec, data.data());
}

void write_exr(const fs::path& path, int width, int height, const std::vector<std::string>& channels,
               const std::vector<float>& data) {
  StagedOutputs outputs;
  write_exr(outputs, path, width, height, channels, data);
  outputs.commit();
}

FloatImage read_float_image(const fs::path& path) {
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
}

}  // namespace qtrace::io
