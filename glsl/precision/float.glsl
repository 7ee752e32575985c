// The precision macros of the generated scene and of the glsl/sdf/ library, in float32
// (scene_api.glsl; glsl/precision/end.glsl removes them again).
#define real float
#define rvec2 vec2
#define rvec3 vec3
#define rmat3 mat3
#define R(x) real(x)
