// The JSON scene format, version 1 (docs/scene-format.md): JSON values -> DraftNode tree -> Scene.
#include <cmath>

#include <fmt/format.h>

#include "json_reader.hpp"
#include "scene.hpp"
#include "scene_build.hpp"

namespace qtrace::scene {
namespace {

using detail::DraftNode;
using json::Type;
using json::Value;

struct FieldSpec {
  std::vector<std::string_view> all;       // besides "type" and "color"
  std::vector<std::string_view> required;
};

FieldSpec field_spec(const NodeKindInfo& info) {
  FieldSpec spec;
  std::string_view rest = info.fields;
  while (!rest.empty()) {
    const std::size_t space = rest.find(' ');
    std::string_view word = rest.substr(0, space);
    rest = space == std::string_view::npos ? std::string_view() : rest.substr(space + 1);
    if (word.empty()) continue;
    const bool required = word.back() == '*';
    if (required) word.remove_suffix(1);
    spec.all.push_back(word);
    if (required) spec.required.push_back(word);
  }
  return spec;
}

std::string join(const std::vector<std::string_view>& words) {
  std::string out;
  for (std::size_t i = 0; i < words.size(); ++i) out += (i ? ", " : "") + std::string(words[i]);
  return out;
}

std::string article(std::string_view word) {
  // "an offset", "an intersection", but "a union".
  const bool vowel = !word.empty() && std::string_view("aeio").find(word.front()) != std::string_view::npos;
  return fmt::format("{} {}", vowel ? "an" : "a", word);
}

class Reader {
 public:
  explicit Reader(const std::string& file) : file_(file) {}

  Scene read(const Value& doc) {
    if (doc.type != Type::Object) {
      fail(doc, fmt::format("a scene file must be a JSON object, not {}", json::type_name(doc.type)), "");
    }
    static const std::vector<std::string_view> kTop = {"qtrace_scene", "name", "description", "camera", "root"};
    check_keys(doc, kTop, "", "a scene file");

    const Value* version = doc.find("qtrace_scene");
    if (!version) fail(doc, "missing field \"qtrace_scene\": 1 (the format version; is this a qtrace scene?)", "");
    const double v = number(*version, "/qtrace_scene", "qtrace_scene");
    if (v != kFormatVersion) {
      fail(*version, fmt::format("unsupported scene format version {} (this qtrace reads version {})", v, kFormatVersion),
           "/qtrace_scene");
    }

    Scene scene;
    scene.source_file = file_;
    if (const Value* name = doc.find("name")) scene.name = string(*name, "/name", "name");
    if (const Value* desc = doc.find("description")) scene.description = string(*desc, "/description", "description");
    if (const Value* cam = doc.find("camera")) scene.camera = camera(*cam);

    const Value* root = doc.find("root");
    if (!root) fail(doc, "missing field \"root\" (the scene's node tree)", "");
    DraftNode tree = node(*root, "/root", 1);
    detail::finalize(std::move(tree), scene);
    scene.world_up = glm::dvec3(0.0, 1.0, 0.0);
    detail::check_precision(scene);
    return scene;
  }

 private:
  const std::string& file_;
  detail::NodeCounter counter_;

  SourceLoc loc(const Value& v) const { return {file_, v.line, v.col}; }

  [[noreturn]] void fail(const Value& v, std::string_view message, const std::string& path) const {
    throw_input_error(loc(v), message, detail::shorten_path(path));
  }

  static std::string sub(const std::string& path, std::string_view key) {
    return path + "/" + json::escape_path_segment(key);
  }

  // Rejects keys outside `allowed` (at the key), with a suggestion when one is close.
  void check_keys(const Value& obj, const std::vector<std::string_view>& allowed, const std::string& path,
                  std::string_view what) const {
    for (const json::Member& m : obj.members) {
      bool ok = false;
      for (std::string_view a : allowed) ok = ok || m.key == a;
      if (ok) continue;
      const std::string near = detail::closest_word(m.key, allowed);
      throw_input_error(SourceLoc{file_, m.line, m.col},
                        fmt::format("unknown field {} in {} (allowed: {}){}", detail::quote(m.key), what, join(allowed),
                                    near.empty() ? "" : fmt::format("; did you mean \"{}\"?", near)),
                        detail::shorten_path(sub(path, m.key)));
    }
  }

  // ---- Typed values --------------------------------------------------------------------------------
  double number(const Value& v, const std::string& path, std::string_view name) const {
    if (v.type != Type::Number) {
      fail(v, fmt::format("\"{}\" must be a number, not {}", name, json::type_name(v.type)), path);
    }
    if (!(std::abs(v.number) <= kMaxMagnitude)) {
      fail(v, fmt::format("\"{}\" = {} is out of range (numbers must lie within +-{:g})", name, v.number, kMaxMagnitude),
           path);
    }
    return v.number;
  }

  double positive(const Value& v, const std::string& path, std::string_view name) const {
    const double x = number(v, path, name);
    if (!(x > 0.0)) fail(v, fmt::format("\"{}\" must be > 0 (got {})", name, x), path);
    return x;
  }

  double non_negative(const Value& v, const std::string& path, std::string_view name) const {
    const double x = number(v, path, name);
    if (!(x >= 0.0)) fail(v, fmt::format("\"{}\" must be >= 0 (got {})", name, x), path);
    return x;
  }

  std::string string(const Value& v, const std::string& path, std::string_view name) const {
    if (v.type != Type::String) fail(v, fmt::format("\"{}\" must be a string, not {}", name, json::type_name(v.type)), path);
    return v.text;
  }

  const Value& array(const Value& v, const std::string& path, std::string_view name, std::size_t size,
                     std::string_view of) const {
    if (v.type != Type::Array || v.items.size() != size) {
      const std::string got = v.type == Type::Array ? fmt::format("an array of {}", v.items.size())
                                                    : std::string(json::type_name(v.type));
      fail(v, fmt::format("\"{}\" must be an array of {} {}, not {}", name, size, of, got), path);
    }
    return v;
  }

  glm::dvec3 vec3(const Value& v, const std::string& path, std::string_view name) const {
    array(v, path, name, 3, "numbers");
    glm::dvec3 out;
    for (int i = 0; i < 3; ++i) out[i] = number(v.items[i], sub(path, std::to_string(i)), fmt::format("{}[{}]", name, i));
    return out;
  }

  glm::dvec3 positive3(const Value& v, const std::string& path, std::string_view name) const {
    const glm::dvec3 out = vec3(v, path, name);
    for (int i = 0; i < 3; ++i) {
      if (!(out[i] > 0.0)) {
        fail(v.items[i], fmt::format("\"{}[{}]\" must be > 0 (got {})", name, i, out[i]), sub(path, std::to_string(i)));
      }
    }
    return out;
  }

  glm::dvec3 unit3(const Value& v, const std::string& path, std::string_view name) const {
    const glm::dvec3 out = vec3(v, path, name);
    const double len = glm::length(out);
    if (!(len > 1e-12)) fail(v, fmt::format("\"{}\" must not be the zero vector", name), path);
    return out / len;
  }

  Axis axis(const Value* v, const std::string& path) const {
    if (!v) return Axis::Z;
    if (v->type == Type::String && (v->text == "x" || v->text == "y" || v->text == "z")) {
      return static_cast<Axis>(v->text[0] - 'x');
    }
    const std::string got = v->type == Type::String ? detail::quote(v->text) : std::string(json::type_name(v->type));
    fail(*v, fmt::format("\"axis\" must be \"x\", \"y\" or \"z\", not {}", got), path);
  }

  glm::dvec3 color(const Value& v, const std::string& path) const {
    const glm::dvec3 c = vec3(v, path, "color");
    for (int i = 0; i < 3; ++i) {
      if (!(c[i] >= 0.0 && c[i] <= 1.0)) {
        fail(v.items[i], fmt::format("\"color[{}]\" must lie in [0, 1] (got {})", i, c[i]), sub(path, std::to_string(i)));
      }
    }
    return c;
  }

  Camera camera(const Value& v) const {
    const std::string path = "/camera";
    if (v.type != Type::Object) fail(v, fmt::format("\"camera\" must be an object, not {}", json::type_name(v.type)), path);
    static const std::vector<std::string_view> kKeys = {"eye", "target", "up", "fov_y"};
    check_keys(v, kKeys, path, "the camera");
    Camera cam;
    const Value* eye = v.find("eye");
    const Value* target = v.find("target");
    if (!eye) fail(v, "missing field \"eye\" (the camera needs eye and target)", path);
    if (!target) fail(v, "missing field \"target\" (the camera needs eye and target)", path);
    cam.eye = vec3(*eye, sub(path, "eye"), "eye");
    cam.target = vec3(*target, sub(path, "target"), "target");
    if (const Value* up = v.find("up")) cam.up = vec3(*up, sub(path, "up"), "up");
    if (const Value* fov = v.find("fov_y")) {
      cam.fov_y_deg = number(*fov, sub(path, "fov_y"), "fov_y");
      if (!(cam.fov_y_deg > 0.0 && cam.fov_y_deg < 180.0)) {
        fail(*fov, fmt::format("\"fov_y\" must lie strictly between 0 and 180 degrees (got {})", cam.fov_y_deg),
             sub(path, "fov_y"));
      }
    }
    const glm::dvec3 dir = cam.target - cam.eye;
    if (glm::length(dir) == 0.0) fail(v, "\"eye\" and \"target\" are the same point", path);
    if (glm::length(cam.up) == 0.0) fail(v, "\"up\" must not be the zero vector", path);
    if (glm::length(glm::cross(glm::normalize(dir), glm::normalize(cam.up))) < 1e-9) {
      fail(v, "\"up\" is parallel to the viewing direction (target - eye)", path);
    }
    return cam;
  }

  // ---- Nodes -------------------------------------------------------------------------------------
  DraftNode node(const Value& v, const std::string& path, int depth) {
    // Checked before recursing into children (the JSON reader has bounded the nesting already).
    if (depth > kMaxDepth) fail(v, fmt::format("nodes nested deeper than {} levels (the limit)", kMaxDepth), path);
    if (v.type != Type::Object) fail(v, fmt::format("a node must be an object, not {}", json::type_name(v.type)), path);

    std::vector<std::string_view> keywords;
    for (const NodeKindInfo& k : node_kinds()) keywords.push_back(k.keyword);
    const Value* type = v.find("type");
    if (!type) fail(v, fmt::format("a node needs a \"type\" (one of: {})", join(keywords)), path);
    if (type->type != Type::String) {
      fail(*type, fmt::format("\"type\" must be a string, not {}", json::type_name(type->type)), sub(path, "type"));
    }
    const std::optional<NodeKind> kind = kind_from_keyword(type->text);
    if (!kind) {
      const std::string near = detail::closest_word(type->text, keywords);
      fail(*type,
           fmt::format("unknown node type {}{}", detail::quote(type->text),
                       near.empty() ? fmt::format(" (known types: {})", join(keywords))
                                    : fmt::format("; did you mean \"{}\"?", near)),
           sub(path, "type"));
    }
    const NodeKindInfo& info = kind_info(*kind);
    const FieldSpec spec = field_spec(info);
    std::vector<std::string_view> allowed = {"type", "color"};
    allowed.insert(allowed.end(), spec.all.begin(), spec.all.end());
    check_keys(v, allowed, path, article(info.keyword));
    for (std::string_view req : spec.required) {
      if (!v.find(req)) {
        fail(v, fmt::format("missing field \"{}\" ({} needs: {})", req, article(info.keyword), join(spec.required)),
             path);
      }
    }

    DraftNode draft;
    Node& n = draft.node;
    n.kind = *kind;
    n.loc = loc(v);
    n.where = path;
    if (const Value* c = v.find("color")) n.color = color(*c, sub(path, "color"));
    counter_.add(n);

    auto field = [&](std::string_view key) -> const Value& { return *v.find(key); };
    auto at = [&](std::string_view key) { return sub(path, key); };
    switch (*kind) {
      case NodeKind::sphere: n.r = positive(field("r"), at("r"), "r"); break;
      case NodeKind::box: n.half_size = 0.5 * positive3(field("size"), at("size"), "size"); break;
      case NodeKind::cylinder:
        n.r = positive(field("r"), at("r"), "r");
        n.half_h = 0.5 * positive(field("h"), at("h"), "h");
        n.axis = axis(v.find("axis"), at("axis"));
        break;
      case NodeKind::cone:
        n.r1 = non_negative(field("r1"), at("r1"), "r1");
        n.r2 = non_negative(field("r2"), at("r2"), "r2");
        if (n.r1 == 0.0 && n.r2 == 0.0) fail(field("r2"), "\"r1\" and \"r2\" cannot both be 0", at("r2"));
        n.half_h = 0.5 * positive(field("h"), at("h"), "h");
        n.axis = axis(v.find("axis"), at("axis"));
        break;
      case NodeKind::torus:
        n.major = positive(field("R"), at("R"), "R");
        n.r = positive(field("r"), at("r"), "r");
        n.axis = axis(v.find("axis"), at("axis"));
        break;
      case NodeKind::plane: {
        const glm::dvec3 raw = vec3(field("normal"), at("normal"), "normal");
        const double len = glm::length(raw);
        if (!(len > 1e-12)) fail(field("normal"), "\"normal\" must not be the zero vector", at("normal"));
        n.normal = raw / len;
        n.d = number(field("d"), at("d"), "d") / len;
        break;
      }
      case NodeKind::smooth_union:
      case NodeKind::smooth_intersection:
      case NodeKind::smooth_difference: n.k = positive(field("k"), at("k"), "k"); break;
      case NodeKind::offset: n.r = number(field("r"), at("r"), "r"); break;
      case NodeKind::translate: n.xf = detail::make_translate(vec3(field("v"), at("v"), "v")); break;
      case NodeKind::rotate:
        n.xf = detail::make_rotate(unit3(field("axis"), at("axis"), "axis"), number(field("deg"), at("deg"), "deg"));
        break;
      case NodeKind::scale: {
        const Value& s = field("s");
        glm::dvec3 factors;
        if (s.type == Type::Number) {
          factors = glm::dvec3(number(s, at("s"), "s"));
          if (!(factors.x > 0.0)) fail(s, fmt::format("\"s\" must be > 0 (got {}); use a matrix to mirror", factors.x), at("s"));
        } else if (s.type == Type::Array) {
          factors = positive3(s, at("s"), "s");
        } else {
          fail(s, fmt::format("\"s\" must be a number or an array of 3 numbers, not {}", json::type_name(s.type)), at("s"));
        }
        n.xf = detail::make_scale(factors);
        break;
      }
      case NodeKind::matrix: {
        const Value& m = field("m");
        array(m, at("m"), "m", 4, "rows");
        glm::dmat3 a(1.0);
        glm::dvec3 t(0.0);
        for (int row = 0; row < 4; ++row) {
          const std::string rp = sub(at("m"), std::to_string(row));
          const Value& r = array(m.items[row], rp, fmt::format("m[{}]", row), 4, "numbers");
          for (int col = 0; col < 4; ++col) {
            const double x = number(r.items[col], sub(rp, std::to_string(col)), fmt::format("m[{}][{}]", row, col));
            if (row < 3 && col < 3) a[col][row] = x;
            if (row < 3 && col == 3) t[row] = x;
            if (row == 3 && x != (col == 3 ? 1.0 : 0.0)) {
              fail(r, "the last row of \"m\" must be [0, 0, 0, 1] (affine maps only)", rp);
            }
          }
        }
        n.xf = detail::make_affine(a, t, loc(m), at("m"));
        break;
      }
      case NodeKind::union_:
      case NodeKind::intersection:
      case NodeKind::difference:
      case NodeKind::complement: break;
    }

    if (!is_primitive(*kind)) {
      const Value& children = field("children");
      const std::string cp = at("children");
      if (children.type != Type::Array) {
        fail(children, fmt::format("\"children\" must be an array of nodes, not {}", json::type_name(children.type)), cp);
      }
      if (children.items.empty()) {
        fail(children, fmt::format("\"children\" is empty: {} needs at least one child", article(info.keyword)), cp);
      }
      draft.children.reserve(children.items.size());
      for (std::size_t i = 0; i < children.items.size(); ++i) {
        draft.children.push_back(node(children.items[i], sub(cp, std::to_string(i)), depth + 1));
      }
    }
    return draft;
  }
};

}  // namespace

Scene parse_json_scene(std::string_view text, const std::string& file_name) {
  const Value doc = json::parse(text, file_name);
  Reader reader(file_name);
  return reader.read(doc);
}

}  // namespace qtrace::scene
