// Removes the precision macros of glsl/precision/float.glsl or double.glsl, so that shaders may use
// the names.
#undef R
#undef rmat3
#undef rvec3
#undef rvec2
#undef real
