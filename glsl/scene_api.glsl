// scene_api.glsl: the scene interface of every qtrace shader. Include this, never scene.glsl.
//
// After `#include "scene_api.glsl"` a shader has
//     float sdf(vec3 p)         the scene's signed distance bound (1-Lipschitz; exact where every
//                               node on the way is exact, see docs/scene-format.md)
//     vec3  sdf_color(vec3 p)   the colour of the closest part (rule: docs/scene-format.md)
// and, only when QTRACE_FLOAT64 is defined before the include (the device needs shaderFloat64),
//     double sdf(dvec3 p)       the same tree in double precision, with double literals.
//
// "scene.glsl" is generated per scene by scenegen (glsl_emitter.hpp) and supplied to the compiler
// as a virtual file. It is written once with the precision macros of glsl/precision/ and included once per
// precision; the glsl/sdf/ library files it includes are written the same way. Literals are
// written R(<x>lf): a double constant, converted to real at compile time (so the float pass holds
// no double at all). The macros are removed again at the end, so that shaders may use the names.
//
// With QT_PRUNE defined the same functions come from the tape interpreter instead (prune/tape.glsl:
// each point evaluates only the part of the scene its cell of the pruning grid needs, with the
// scene's data in two texel buffers), and the scene's generated constants come from the virtual
// file "scene_tape.glsl". QTRACE_FLOAT64 is not available then: the float64 ground truth always
// evaluates the whole scene. With QT_PRUNE_INLINE_OUTSIDE as well, points outside the pruning grid
// evaluate the inlined scene.glsl instead of the full expression's tape (docs/pruning.md, §4).
#ifndef QTRACE_SCENE_API_GLSL
#define QTRACE_SCENE_API_GLSL

#ifdef QT_PRUNE
// The pruned scene (docs/pruning.md): the generated scene_tape.glsl (this scene's constants and the
// glsl/sdf/ files of its leaf kinds) and the tape interpreter, in float32.
#include "precision/float.glsl"
#ifdef QT_PRUNE_INLINE_OUTSIDE
// Points outside the pruning grid (rays from the camera, before they reach the scene) evaluate the
// whole scene inlined, as qt_inline_sdf: exact, and faster there than the interpreter on the full
// expression. It includes the glsl/sdf/ files of the tape's leaf kinds too.
#define sdf qt_inline_sdf
#define QT_SCENE_COLOR 0
#include "scene.glsl"
#undef QT_SCENE_COLOR
#undef sdf
#define QT_TAPE_LIBRARY_INCLUDED 1
#endif
#include "scene_tape.glsl"
#include "prune/tape.glsl"
#include "precision/end.glsl"
#elif defined(QT_GUARDS)
// Guarded inline code (docs/pruning.md): the generated scene.glsl with guards, in float32 only.
#include "precision/float.glsl"
#include "scene_grid.glsl"
#include "prune/guards.glsl"
#define QT_SCENE_COLOR 1
#include "scene.glsl"
#undef QT_SCENE_COLOR
#include "precision/end.glsl"
#else

#include "precision/float.glsl"
#define QT_SCENE_COLOR 1
#include "scene.glsl"
#undef QT_SCENE_COLOR
#include "precision/end.glsl"

#ifdef QTRACE_FLOAT64
#include "precision/double.glsl"
#define QT_SCENE_COLOR 0
#include "scene.glsl"
#undef QT_SCENE_COLOR
#include "precision/end.glsl"
#endif

#endif  // QT_PRUNE

#endif
