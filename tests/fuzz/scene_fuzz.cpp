#include "scene_fuzz.hpp"

#include <exception>
#include <typeinfo>

#include "message_check.hpp"
#include "scenegen/glsl_emitter.hpp"
#include "scenegen/scene.hpp"

namespace qtrace::fuzz {

Outcome check_scene_text(Format format, std::string_view text) {
  const std::string file = format == Format::Json ? "fuzz.json" : "fuzz.csg";
  Outcome out;
  try {
    const scene::Scene s = format == Format::Json ? scene::parse_json_scene(text, file) : scene::parse_csg_scene(text, file);
    const std::string glsl = scene::emit_glsl(s);
    if (glsl.find("real sdf(rvec3 p)") == std::string::npos) out.problem = "accepted, but the GLSL has no sdf()";
    if (!s.bounds.finite()) out.problem = "accepted an unbounded scene";
    out.accepted = out.problem.empty();
  } catch (const scene::InputError& e) {
    if (const std::string bad = test::bad_error_message(e.what(), file); !bad.empty()) {
      out.problem = "InputError message " + bad + ": " + std::string(e.what()).substr(0, 300);
    }
  } catch (const std::exception& e) {
    // Anything else would reach main() as an internal failure: exit code 1 for user input.
    out.problem = std::string("not an InputError: ") + typeid(e).name() + ": " + std::string(e.what()).substr(0, 300);
  } catch (...) {
    out.problem = "an exception that is not a std::exception";
  }
  return out;
}

}  // namespace qtrace::fuzz
