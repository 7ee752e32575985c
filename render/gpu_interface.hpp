#pragma once
// The C++ side of glsl/render_interface.h: the same structs, with the GLSL vector types mapped to
// plain structs of the same size and alignment.
#include <cstdint>

namespace qtrace::render::gpu {

struct vec4 { float x, y, z, w; };
struct uvec4 { std::uint32_t x, y, z, w; };
#include "glsl/render_interface.h"

static_assert(sizeof(RenderParams) == 128, "RenderParams must match the std430 push-constant block");
static_assert(sizeof(FieldParams) == 64, "FieldParams must match the std140 uniform block");
static_assert(sizeof(FieldRayChunk) == 32, "FieldRayChunk must match the push-constant block");
static_assert(sizeof(FieldWorkHeader) == 16, "FieldWorkHeader must match the std430 buffer header");

}  // namespace qtrace::render::gpu
