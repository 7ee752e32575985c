#include "scene.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <numbers>
#include <random>
#include <sstream>
#include <system_error>

#include <fmt/format.h>

#include "scene_build.hpp"

extern char** environ;

namespace qtrace::scene {

// ---- Node kinds ------------------------------------------------------------------------------------
namespace {
constexpr NodeKindInfo kKinds[] = {
#define QT_NODE(id, keyword, category, distance, glsl_file, fields) \
  {NodeKind::id, keyword, NodeCategory::category, DistanceTag::distance, glsl_file, fields},
#include "node_kinds.def"
#undef QT_NODE
};
}  // namespace

std::span<const NodeKindInfo> node_kinds() { return kKinds; }

const NodeKindInfo& kind_info(NodeKind kind) { return kKinds[static_cast<std::size_t>(kind)]; }

std::string_view keyword(NodeKind kind) { return kind_info(kind).keyword; }

std::optional<NodeKind> kind_from_keyword(std::string_view word) {
  for (const NodeKindInfo& k : kKinds)
    if (k.keyword == word) return k.kind;
  return std::nullopt;
}

// ---- Errors ----------------------------------------------------------------------------------------
std::string format_error(const SourceLoc& loc, std::string_view message, std::string_view path) {
  // Every part may hold text from the file (or the file's own name): printable() escapes control
  // characters, so the message is one line and nothing in it reaches the terminal as a command.
  std::string out = detail::printable(loc.file);
  if (loc.line > 0) out += fmt::format(":{}:{}", loc.line, std::max(loc.col, 1));
  out += ": ";
  out += detail::printable(message);
  if (!path.empty()) out += fmt::format(" (at {})", detail::printable(path));
  return out;
}

void throw_input_error(const SourceLoc& loc, std::string_view message, std::string_view path) {
  throw InputError(format_error(loc, message, path));
}

// ---- Aabb ------------------------------------------------------------------------------------------
glm::dvec3 Aabb::size() const { return empty() ? glm::dvec3(0.0) : hi - lo; }
double Aabb::diagonal() const { return glm::length(size()); }
glm::dvec3 Aabb::center() const { return 0.5 * (lo + hi); }
bool Aabb::empty() const { return !(lo.x <= hi.x && lo.y <= hi.y && lo.z <= hi.z); }
bool Aabb::finite() const {
  return !empty() && std::isfinite(lo.x) && std::isfinite(lo.y) && std::isfinite(lo.z) && std::isfinite(hi.x) &&
         std::isfinite(hi.y) && std::isfinite(hi.z);
}
bool Aabb::contains(const glm::dvec3& p, double slack) const {
  for (int i = 0; i < 3; ++i)
    if (!(p[i] >= lo[i] - slack && p[i] <= hi[i] + slack)) return false;
  return true;
}
bool Aabb::contains(const Aabb& o, double slack) const {
  if (o.empty()) return true;
  return contains(o.lo, slack) && contains(o.hi, slack);
}
Aabb Aabb::everything() {
  const double inf = std::numeric_limits<double>::infinity();
  return {glm::dvec3(-inf), glm::dvec3(inf)};
}

glm::dvec3 default_color() { return glm::dvec3(0.75); }

// ---- Cameras ---------------------------------------------------------------------------------------
Camera default_camera(const Aabb& bounds, double fov_y_deg) {
  return default_camera(bounds, fov_y_deg, glm::dvec3(0.0, 1.0, 0.0));
}

Camera default_camera(const Aabb& bounds, double fov_y_deg, const glm::dvec3& up) {
  if (!(fov_y_deg > 0.0 && fov_y_deg < 180.0)) throw std::invalid_argument("default_camera: fov_y outside (0, 180)");
  const Aabb box = bounds.finite() ? bounds : Aabb{glm::dvec3(-1.0), glm::dvec3(1.0)};
  glm::dvec3 u = glm::length(up) > 0.0 ? glm::normalize(up) : glm::dvec3(0.0, 1.0, 0.0);
  // Horizontal frame: h1 = x made perpendicular to up (y if up is along x), h2 = up x h1.
  glm::dvec3 h1 = glm::dvec3(1.0, 0.0, 0.0) - u.x * u;
  if (glm::length(h1) < 1e-6) h1 = glm::dvec3(0.0, 1.0, 0.0) - u.y * u;
  h1 = glm::normalize(h1);
  const glm::dvec3 h2 = glm::cross(u, h1);
  const double elevation = 30.0 * std::numbers::pi / 180.0;
  const double azimuth = 45.0 * std::numbers::pi / 180.0;
  const glm::dvec3 dir = std::cos(elevation) * (std::sin(azimuth) * h1 - std::cos(azimuth) * h2) + std::sin(elevation) * u;
  const double radius = std::max(0.5 * box.diagonal(), 1e-6);
  const double distance = 1.1 * radius / std::sin(0.5 * fov_y_deg * std::numbers::pi / 180.0);
  Camera cam;
  cam.target = box.center();
  cam.eye = cam.target + distance * dir;
  cam.up = u;
  cam.fov_y_deg = fov_y_deg;
  return cam;
}

Camera camera_or_default(const Scene& scene) {
  if (scene.camera) return *scene.camera;
  return default_camera(scene.bounds, 45.0, scene.world_up);
}

// ---- Files -----------------------------------------------------------------------------------------
namespace {

[[noreturn]] void file_error(const std::string& file, std::string_view message) {
  throw_input_error(SourceLoc{file, 0, 0}, message);
}

// Every command loads its scenes here, so a warning printed here reaches the user whatever the
// command; the messages were escaped by format_error.
void print_warnings(const Scene& scene) {
  for (const std::string& w : scene.warnings) std::fprintf(stderr, "qtrace: %s\n", w.c_str());
}

std::string read_text_file(const std::filesystem::path& path) {
  const std::string name = path.string();
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) file_error(name, "cannot read: it is a directory");
  std::FILE* f = std::fopen(name.c_str(), "rb");
  if (!f) file_error(name, fmt::format("cannot read: {}", std::strerror(errno)));
  std::string text;
  char buffer[1 << 16];
  std::size_t n = 0;
  while ((n = std::fread(buffer, 1, sizeof buffer, f)) > 0) {
    text.append(buffer, n);
    if (text.size() > kMaxFileBytes) {
      std::fclose(f);
      file_error(name, fmt::format("the file is larger than {} MiB (the limit)", kMaxFileBytes >> 20));
    }
  }
  const bool failed = std::ferror(f) != 0;
  const int err = errno;
  std::fclose(f);
  if (failed) file_error(name, fmt::format("cannot read: {}", std::strerror(err)));
  return text;
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// The full path of an executable found on PATH, or "".
std::string find_on_path(const std::string& program) {
  const char* path = std::getenv("PATH");
  if (!path) return {};
  std::stringstream dirs(path);
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    if (dir.empty()) dir = ".";
    const std::string candidate = dir + "/" + program;
    if (::access(candidate.c_str(), X_OK) == 0 && !std::filesystem::is_directory(candidate)) return candidate;
  }
  return {};
}

// A private temporary folder, removed with everything in it when this object goes.
class TempDir {
 public:
  TempDir() {
    static std::atomic<unsigned> counter{0};
    std::random_device rd;
    const auto base = std::filesystem::temp_directory_path();
    for (int attempt = 0; attempt < 16; ++attempt) {
      path_ = base / fmt::format("qtrace-scad-{}-{}-{:08x}", ::getpid(), counter++, rd());
      std::error_code ec;
      if (std::filesystem::create_directory(path_, ec)) return;
    }
    throw std::runtime_error("cannot create a temporary folder in " + base.string());
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

// The first "ERROR:" line of openscad's log, else its last non-empty line.
std::string openscad_reason(const std::string& log) {
  std::stringstream lines(log);
  std::string line, last;
  while (std::getline(lines, line)) {
    if (line.rfind("ERROR:", 0) == 0) return line;
    if (!line.empty()) last = line;
  }
  return last.empty() ? "no message" : last;
}

Scene load_scad(const std::filesystem::path& file) {
  const std::string name = file.string();
  std::error_code ec;
  if (!std::filesystem::exists(file, ec)) file_error(name, fmt::format("cannot read: {}", std::strerror(ENOENT)));
  const std::string openscad = find_on_path("openscad");
  if (openscad.empty()) {
    file_error(name,
               "cannot read an OpenSCAD .scad file: openscad is not installed (not found on PATH); install it "
               "(Debian: apt install openscad) or export a .csg with `openscad -o model.csg model.scad`");
  }
  TempDir tmp;
  const std::string out = (tmp.path() / "model.csg").string();
  const std::string log = (tmp.path() / "openscad.log").string();
  const std::string input = std::filesystem::absolute(file).string();

  // No shell: the file name reaches openscad as one argument, whatever it contains.
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  std::vector<std::string> args = {openscad, "-o", out, input};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int spawned = posix_spawn(&pid, openscad.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0) file_error(name, fmt::format("cannot run openscad: {}", std::strerror(spawned)));
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) file_error(name, fmt::format("cannot wait for openscad: {}", std::strerror(errno)));
  }
  std::string log_text;
  {
    std::ifstream in(log, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    log_text = ss.str();
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    const std::string how = WIFEXITED(status) ? fmt::format("exit code {}", WEXITSTATUS(status))
                                              : fmt::format("signal {}", WTERMSIG(status));
    file_error(name, fmt::format("openscad failed ({}): {}", how, openscad_reason(log_text)));
  }
  if (!std::filesystem::exists(out, ec)) file_error(name, "openscad wrote no .csg output: " + openscad_reason(log_text));
  const std::string text = read_text_file(out);
  Scene scene = parse_csg_scene(text, name + " (openscad .csg output)");
  scene.source_file = name;
  print_warnings(scene);
  return scene;
}

}  // namespace

Scene load_scene(const std::filesystem::path& file) {
  const std::string name = file.string();
  const std::string ext = lower(file.extension().string());
  if (ext == ".scad") return load_scad(file);
  if (ext != ".json" && ext != ".csg") {
    file_error(name, fmt::format("unknown scene file extension {} (expected .json, .csg or .scad)",
                                 ext.empty() ? std::string("(none)") : "\"" + ext + "\""));
  }
  const std::string text = read_text_file(file);
  Scene scene = ext == ".json" ? parse_json_scene(text, name) : parse_csg_scene(text, name);
  scene.source_file = name;
  print_warnings(scene);
  return scene;
}

}  // namespace qtrace::scene
