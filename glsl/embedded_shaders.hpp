#pragma once
// The GLSL sources of glsl/, embedded at build time (see glsl/embed.cmake).
#include <map>
#include <string>
#include <string_view>

namespace qtrace::shaders {

// Path relative to glsl/ (e.g. "tracers/sphere.glsl") -> file contents.
const std::map<std::string, std::string_view>& embedded_sources();

}  // namespace qtrace::shaders
