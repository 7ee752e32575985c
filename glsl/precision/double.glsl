// The precision macros of the generated scene and of the glsl/sdf/ library, in float64
// (scene_api.glsl; glsl/precision/end.glsl removes them again).
#define real double
#define rvec2 dvec2
#define rvec3 dvec3
#define rmat3 dmat3
#define R(x) real(x)
