#pragma once
// Run-time GLSL -> SPIR-V through the glslang library (not the command-line tool).
//
// Sources come from the GLSL library embedded at build time (glsl/, see glsl/embed.cmake) and from
// "virtual files" supplied by the caller (the generated scene.glsl). #include is resolved by our own
// includer: virtual files first, then the embedded library, relative to the including file's folder
// and then to the library root. Results are cached per process by a hash of the full input.
#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "error.hpp"

namespace qtrace::engine {

struct CompileRequest {
  std::string entry_file;                                    // e.g. "render.comp" (a library or virtual file)
  std::vector<std::pair<std::string, std::string>> defines;  // #define NAME VALUE, in order
  std::map<std::string, std::string> virtual_files;          // e.g. {"scene.glsl", generated source}
  // A folder laid out like glsl/ whose files replace the embedded ones for this request, as
  // QTRACE_GLSL_DIR does for the whole process (a developer's tool, `qtrace bench --glsl-variant`);
  // empty: QTRACE_GLSL_DIR's, if it is set. Virtual files still come first.
  std::string library_dir;
};

struct CompileStats {
  double milliseconds = 0;  // parse + link + SPIR-V generation (0 on a cache hit)
  bool cache_hit = false;
  std::size_t spirv_words = 0;
};

// Compiles a compute shader. Throws ShaderCompileError with the file name, line and glslang's log.
std::vector<std::uint32_t> compile_compute(const CompileRequest& request, CompileStats* stats = nullptr);

// Number of entries in the process-wide SPIR-V cache (for tests).
std::size_t shader_cache_size();

}  // namespace qtrace::engine
