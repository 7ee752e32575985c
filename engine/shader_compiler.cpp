#include "shader_compiler.hpp"

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <mutex>
#include <sstream>
#include <unordered_map>

#include <glslang/Public/ResourceLimits.h>
#include <glslang/Public/ShaderLang.h>
#include <glslang/SPIRV/GlslangToSpv.h>

#include "glsl/embedded_shaders.hpp"

namespace qtrace::engine {
namespace {

// glslang wants InitializeProcess() once per process before any other call.
void ensure_glslang_initialized() {
  static std::once_flag once;
  std::call_once(once, [] { glslang::InitializeProcess(); });
}

std::string parent_dir(const std::string& path) {
  auto slash = path.rfind('/');
  return slash == std::string::npos ? std::string() : path.substr(0, slash + 1);
}

// Collapses "a/./b" and "a/x/../b" so that the same file always has the same name.
std::string normalize(const std::string& path) {
  std::vector<std::string> parts;
  std::stringstream in(path);
  std::string part;
  while (std::getline(in, part, '/')) {
    if (part.empty() || part == ".") continue;
    if (part == ".." && !parts.empty() && parts.back() != "..") {
      parts.pop_back();
    } else {
      parts.push_back(part);
    }
  }
  std::string out;
  for (std::size_t i = 0; i < parts.size(); ++i) out += (i ? "/" : "") + parts[i];
  return out;
}

// Resolves includes from the caller's virtual files, then from the embedded glsl/ library.
class LibraryIncluder : public glslang::TShader::Includer {
 public:
  LibraryIncluder(const std::map<std::string, std::string>& virtual_files, std::string library_dir)
      : virtual_files_(virtual_files), library_dir_(std::move(library_dir)) {}

  const std::string* find(const std::string& name) const {
    if (auto it = virtual_files_.find(name); it != virtual_files_.end()) return &it->second;
    if (const std::string* text = from_override_dir(name)) return text;
    const auto& lib = shaders::embedded_sources();
    if (auto it = lib.find(name); it != lib.end()) {
      auto [slot, inserted] = library_copies_.try_emplace(name, std::string(it->second));
      return &slot->second;
    }
    return nullptr;
  }

  IncludeResult* includeLocal(const char* header, const char* includer, size_t) override {
    // Relative to the including file first, then to the library root.
    std::string relative = normalize(parent_dir(includer ? includer : "") + header);
    if (const std::string* text = find(relative)) return make(relative, *text);
    return includeSystem(header, includer, 0);
  }

  IncludeResult* includeSystem(const char* header, const char*, size_t) override {
    std::string name = normalize(header);
    if (const std::string* text = find(name)) return make(name, *text);
    // glslang reports an IncludeResult with an empty header name as a failed include, with our text.
    errors_.push_back("include not found: " + std::string(header));
    return new IncludeResult("", errors_.back().c_str(), errors_.back().size(), nullptr);
  }

  void releaseInclude(IncludeResult* result) override { delete result; }

 private:
  // The request's library_dir, else QTRACE_GLSL_DIR: a folder laid out like glsl/ whose files replace
  // the embedded ones, so that a shader can be changed and measured without rebuilding the binary (a
  // developer's tool).
  const std::string* from_override_dir(const std::string& name) const {
    static const char* env = std::getenv("QTRACE_GLSL_DIR");
    const char* dir = library_dir_.empty() ? env : library_dir_.c_str();
    if (!dir || !*dir) return nullptr;
    std::ifstream in(std::string(dir) + "/" + name, std::ios::binary);
    if (!in) return nullptr;
    std::stringstream text;
    text << in.rdbuf();
    auto [slot, inserted] = library_copies_.insert_or_assign(name, text.str());
    return &slot->second;
  }

  static IncludeResult* make(const std::string& name, const std::string& text) {
    return new IncludeResult(name, text.c_str(), text.size(), nullptr);
  }
  const std::map<std::string, std::string>& virtual_files_;
  const std::string library_dir_;
  mutable std::map<std::string, std::string> library_copies_;
  std::vector<std::string> errors_;
};

std::string cache_key(const CompileRequest& r) {
  std::string key = r.entry_file;
  key += '\0';
  for (const auto& [name, value] : r.defines) key += name + '=' + value + '\0';
  for (const auto& [name, text] : r.virtual_files) key += name + '\0' + text + '\0';
  key += r.library_dir;
  return key;
}

struct Cache {
  std::mutex mutex;
  // Keyed by the hash of the full input; the full input is kept to rule out collisions.
  std::unordered_multimap<std::size_t, std::pair<std::string, std::vector<std::uint32_t>>> entries;
};
Cache& cache() {
  static Cache c;
  return c;
}

}  // namespace

std::vector<std::uint32_t> compile_compute(const CompileRequest& request, CompileStats* stats) {
  const std::string key = cache_key(request);
  const std::size_t hash = std::hash<std::string>{}(key);
  {
    std::lock_guard lock(cache().mutex);
    auto [first, last] = cache().entries.equal_range(hash);
    for (auto it = first; it != last; ++it) {
      if (it->second.first == key) {
        if (stats) *stats = {0.0, true, it->second.second.size()};
        return it->second.second;
      }
    }
  }

  ensure_glslang_initialized();
  const auto start = std::chrono::steady_clock::now();

  LibraryIncluder includer(request.virtual_files, request.library_dir);
  const std::string* entry = includer.find(request.entry_file);
  if (!entry) throw ShaderCompileError("shader not found: " + request.entry_file);

  std::string preamble;
  for (const auto& [name, value] : request.defines) preamble += "#define " + name + " " + value + "\n";

  glslang::TShader shader(EShLangCompute);
  const char* text = entry->c_str();
  const int length = static_cast<int>(entry->size());
  const char* name = request.entry_file.c_str();
  shader.setStringsWithLengthsAndNames(&text, &length, &name, 1);
  shader.setPreamble(preamble.c_str());
  shader.setEntryPoint("main");
  shader.setEnvInput(glslang::EShSourceGlsl, EShLangCompute, glslang::EShClientVulkan, 100);
  shader.setEnvClient(glslang::EShClientVulkan, glslang::EShTargetVulkan_1_2);
  // SPIR-V 1.5: 1.6 would make glslang emit LocalSizeId, which needs maintenance4.
  shader.setEnvTarget(glslang::EShTargetSpv, glslang::EShTargetSpv_1_5);

  const auto messages = static_cast<EShMessages>(EShMsgSpvRules | EShMsgVulkanRules);
  if (!shader.parse(GetDefaultResources(), 460, false, messages, includer)) {
    throw ShaderCompileError("GLSL compile error in " + request.entry_file + ":\n" + shader.getInfoLog());
  }
  glslang::TProgram program;
  program.addShader(&shader);
  if (!program.link(messages)) {
    throw ShaderCompileError("GLSL link error in " + request.entry_file + ":\n" + program.getInfoLog());
  }

  std::vector<std::uint32_t> spirv;
  spv::SpvBuildLogger logger;
  glslang::SpvOptions options;
  options.validate = false;
  glslang::GlslangToSpv(*program.getIntermediate(EShLangCompute), spirv, &logger, &options);
  if (spirv.empty()) {
    throw ShaderCompileError("SPIR-V generation failed for " + request.entry_file + ":\n" + logger.getAllMessages());
  }

  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  if (stats) *stats = {ms, false, spirv.size()};
  std::lock_guard lock(cache().mutex);
  cache().entries.emplace(hash, std::make_pair(key, spirv));
  return spirv;
}

std::size_t shader_cache_size() {
  std::lock_guard lock(cache().mutex);
  return cache().entries.size();
}

}  // namespace qtrace::engine
