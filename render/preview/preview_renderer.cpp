#include "render/preview/preview_renderer.h"

#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <GL/glext.h>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include "render/preview/preview_camera.h"

namespace bubbles::render {

namespace {

constexpr GLuint kPosition = 0, kNormal = 1, kSphere = 2;  // vertex attribute locations
enum Material : int { kDiffuse = 0, kWater = 1, kBubble = 2, kGlass = 3 };

const char* kVertexShader = R"(#version 330
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec4 a_sphere;   // bubble instance: centre (m), radius (m)
uniform mat4 u_view_proj;
uniform int u_instanced;       // 0: mesh, 1: instanced sphere mesh, 2: one point sprite per sphere
uniform float u_px_per_slope;  // pixels per unit of (lateral offset / depth)
out vec3 v_world;
out vec3 v_normal;
void main() {
  vec3 p = a_position;
  vec3 n = a_normal;
  if (u_instanced == 1) { p = a_sphere.xyz + a_sphere.w * a_position; n = a_position; }
  if (u_instanced == 2) p = a_sphere.xyz;
  v_world = p;
  v_normal = n;
  gl_Position = u_view_proj * vec4(p, 1.0);
  // clip w = depth along the view direction (projection_matrix's last row).
  if (u_instanced == 2) gl_PointSize = max(1.0, 2.0 * a_sphere.w * u_px_per_slope / gl_Position.w);
}
)";

// Two-sided shading: Lambert + Blinn-Phong; Schlick's Fresnel (R0 = 0.02, water) for rims.
const char* kFragmentShader = R"(#version 330
in vec3 v_world;
in vec3 v_normal;
uniform vec3 u_eye;
uniform vec3 u_light;
uniform vec3 u_color;
uniform float u_opacity;
uniform float u_checker;   // checker cell size (m) on x/z; 0: none
uniform int u_material;
uniform int u_sprite;      // 1: a point sprite; the normal comes from gl_PointCoord
uniform vec3 u_cam_u;      // camera right, up, view direction (world)
uniform vec3 u_cam_v;
uniform vec3 u_cam_w;
out vec4 o_color;
void main() {
  vec3 n = normalize(v_normal);
  if (u_sprite == 1) {
    vec2 d = 2.0 * gl_PointCoord - 1.0;   // gl_PointCoord: origin at the sprite's upper left
    float dd = dot(d, d);
    if (dd > 1.0) discard;
    n = d.x * u_cam_u - d.y * u_cam_v - sqrt(1.0 - dd) * u_cam_w;
  }
  vec3 v = normalize(u_eye - v_world);
  if (dot(n, v) < 0.0) n = -n;
  vec3 l = normalize(u_light);
  float ndl = max(dot(n, l), 0.0);
  float ndv = clamp(dot(n, v), 0.0, 1.0);
  float spec = pow(max(dot(n, normalize(l + v)), 0.0), 80.0);
  float fresnel = 0.02 + 0.98 * pow(1.0 - ndv, 5.0);
  vec3 c = u_color;
  if (u_material == 0) {
    if (u_checker > 0.0) {
      ivec2 q = ivec2(floor(v_world.xz / u_checker));
      if (((q.x + q.y) & 1) == 1) c *= 0.6;
    }
    o_color = vec4(c * (0.3 + 0.7 * ndl), 1.0);
  } else if (u_material == 1) {
    vec3 sky = vec3(0.85, 0.92, 1.0);
    o_color = vec4(c * (0.35 + 0.55 * ndl) + sky * fresnel + vec3(spec), u_opacity + (1.0 - u_opacity) * fresnel);
  } else if (u_material == 2) {
    float rim = pow(1.0 - ndv, 2.0);
    o_color = vec4(mix(c * (0.55 + 0.35 * ndl), vec3(1.0), rim) + vec3(0.8 * spec), 1.0);
  } else {
    o_color = vec4(c + vec3(spec), u_opacity + (1.0 - u_opacity) * 0.5 * fresnel);
  }
}
)";

GLuint compile(GLenum kind, const char* src) {
  const GLuint s = glCreateShader(kind);
  glShaderSource(s, 1, &src, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048] = {};
    glGetShaderInfoLog(s, sizeof log, nullptr, log);
    throw std::runtime_error(std::string("preview: shader does not compile: ") + log);
  }
  return s;
}

void check_gl(const char* where) {
  const GLenum e = glGetError();
  if (e != GL_NO_ERROR) throw std::runtime_error(std::string("preview: GL error ") + std::to_string(e) + " " + where);
}

// Unit icosphere as a triangle soup (positions = normals), `levels` midpoint subdivisions:
// 20 * 4^levels triangles.
std::vector<Vec3f> icosphere(int levels) {
  const float t = (1.0f + std::sqrt(5.0f)) / 2.0f;
  const Vec3f v[12] = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                       {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  const int f[20][3] = {{0, 11, 5}, {0, 5, 1}, {0, 1, 7}, {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                        {11, 10, 2}, {10, 7, 6}, {7, 1, 8}, {3, 9, 4}, {3, 4, 2}, {3, 2, 6}, {3, 6, 8},
                        {3, 8, 9}, {4, 9, 5}, {2, 4, 11}, {6, 2, 10}, {8, 6, 7}, {9, 8, 1}};
  std::vector<Vec3f> tris;
  for (const auto& face : f)
    for (int k : face) tris.push_back(normalize(v[k]));
  for (int l = 0; l < levels; ++l) {
    std::vector<Vec3f> finer;
    for (std::size_t i = 0; i < tris.size(); i += 3) {
      const Vec3f a = tris[i], b = tris[i + 1], c = tris[i + 2];
      const Vec3f ab = normalize(a + b), bc = normalize(b + c), ca = normalize(c + a);
      finer.insert(finer.end(), {a, ab, ca, ab, b, bc, ca, bc, c, ab, bc, ca});
    }
    tris.swap(finer);
  }
  return tris;
}

// Depth range (m along the view direction) that holds everything drawn, with margin.
std::pair<float, float> depth_range(const CameraSettings& c, const RenderFrame& frame, const WaterMesh& water) {
  const Vec3f w = normalize(c.target - c.eye);
  float lo = std::numeric_limits<float>::max(), hi = -lo;
  const auto add = [&](const Vec3f& p, float r) {
    const float d = dot(p - c.eye, w);
    lo = std::min(lo, d - r);
    hi = std::max(hi, d + r);
  };
  for (const Vec3f& p : water.positions) add(p, 0.0f);
  for (const Mesh& m : frame.meshes)
    for (const Vec3f& p : m.vertices) add(p, 0.0f);
  for (std::size_t b = 0; b < frame.bubble_count(); ++b)
    add({frame.bubbles[4 * b], frame.bubbles[4 * b + 1], frame.bubbles[4 * b + 2]}, frame.bubbles[4 * b + 3]);
  if (hi <= 0.0f) return {0.01f, 100.0f};  // nothing in front of the eye
  const float z_far = hi * 1.02f + 1e-4f;
  const float z_near = std::max(lo * 0.98f, z_far * 1e-4f);
  return {z_near, z_far};
}

// Triangle soup with flat (face) normals of a mesh.
void flat_soup(const Mesh& m, std::vector<Vec3f>& pos, std::vector<Vec3f>& nrm) {
  pos.clear();
  nrm.clear();
  for (const Vec3i& t : m.triangles) {
    const Vec3f a = m.vertices[std::size_t(t.x)], b = m.vertices[std::size_t(t.y)], c = m.vertices[std::size_t(t.z)];
    const Vec3f n = cross(b - a, c - a);
    const Vec3f un = length(n) > 0.0f ? normalize(n) : Vec3f(0, 1, 0);
    pos.insert(pos.end(), {a, b, c});
    nrm.insert(nrm.end(), {un, un, un});
  }
}

}  // namespace

struct PreviewRenderer::Gl {
  GLuint program = 0, vao = 0;
  GLuint buffers[4] = {};  // positions, normals, indices / instances, sphere mesh
  GLint u_view_proj = -1, u_instanced = -1, u_eye = -1, u_light = -1, u_color = -1, u_opacity = -1,
        u_checker = -1, u_material = -1, u_px_per_slope = -1, u_sprite = -1, u_cam_u = -1, u_cam_v = -1, u_cam_w = -1;
  std::vector<Vec3f> sphere_meshes[4];  // [0] unused (point sprites), 80, 320 and 1280 triangles
};

PreviewLook preview_look(const RenderSettings& settings) {
  PreviewLook look;
  if (length(settings.environment.sun_direction) > 0.0f) look.light_direction = settings.environment.sun_direction;
  return look;
}

PreviewRenderer::PreviewRenderer(HeadlessGl& gl) : gl_(gl) {}

// GL objects live as long as the context (HeadlessGl), which outlives the renderer and frees
// them when destroyed; deleting them here could hit another context made current since.
PreviewRenderer::~PreviewRenderer() = default;

PreviewImage PreviewRenderer::draw(const RenderFrame& frame, const WaterMesh& water, const CameraSettings& camera,
                                   const PreviewLook& look, BubbleLodCounts* lod) {
  const int width = camera.width, height = camera.height;
  gl_.make_current(width, height);
  if (!state_) {
    auto s = std::make_unique<Gl>();
    const GLuint vs = compile(GL_VERTEX_SHADER, kVertexShader), fs = compile(GL_FRAGMENT_SHADER, kFragmentShader);
    s->program = glCreateProgram();
    glAttachShader(s->program, vs);
    glAttachShader(s->program, fs);
    glLinkProgram(s->program);
    glDeleteShader(vs);
    glDeleteShader(fs);
    GLint ok = 0;
    glGetProgramiv(s->program, GL_LINK_STATUS, &ok);
    if (!ok) throw std::runtime_error("preview: shader program does not link");
    s->u_view_proj = glGetUniformLocation(s->program, "u_view_proj");
    s->u_instanced = glGetUniformLocation(s->program, "u_instanced");
    s->u_eye = glGetUniformLocation(s->program, "u_eye");
    s->u_light = glGetUniformLocation(s->program, "u_light");
    s->u_color = glGetUniformLocation(s->program, "u_color");
    s->u_opacity = glGetUniformLocation(s->program, "u_opacity");
    s->u_checker = glGetUniformLocation(s->program, "u_checker");
    s->u_material = glGetUniformLocation(s->program, "u_material");
    s->u_px_per_slope = glGetUniformLocation(s->program, "u_px_per_slope");
    s->u_sprite = glGetUniformLocation(s->program, "u_sprite");
    s->u_cam_u = glGetUniformLocation(s->program, "u_cam_u");
    s->u_cam_v = glGetUniformLocation(s->program, "u_cam_v");
    s->u_cam_w = glGetUniformLocation(s->program, "u_cam_w");
    glGenVertexArrays(1, &s->vao);
    glGenBuffers(4, s->buffers);
    s->sphere_meshes[1] = icosphere(1);
    s->sphere_meshes[2] = icosphere(2);
    s->sphere_meshes[3] = icosphere(3);
    check_gl("creating the preview program");
    state_ = std::move(s);
  }
  Gl& s = *state_;
  const auto [z_near, z_far] = depth_range(camera, frame, water);
  const Mat4 view_proj = projection_matrix(camera, z_near, z_far) * view_matrix(camera);

  glViewport(0, 0, width, height);
  glDisable(GL_DITHER);
  glDisable(GL_CULL_FACE);
  glDisable(GL_BLEND);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDepthMask(GL_TRUE);
  glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  glClearColor(look.background.x, look.background.y, look.background.z, 1.0f);
  glClearDepth(1.0);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);

  glUseProgram(s.program);
  glBindVertexArray(s.vao);
  glUniformMatrix4fv(s.u_view_proj, 1, GL_FALSE, view_proj.m.data());
  glUniform3f(s.u_eye, camera.eye.x, camera.eye.y, camera.eye.z);
  glUniform3f(s.u_light, look.light_direction.x, look.light_direction.y, look.light_direction.z);
  glUniform1i(s.u_instanced, 0);
  glUniform1i(s.u_sprite, 0);
  glUniform1f(s.u_checker, 0.0f);
  const auto set_material = [&](Material m, const Vec3f& color, float opacity) {
    glUniform1i(s.u_material, m);
    glUniform3f(s.u_color, color.x, color.y, color.z);
    glUniform1f(s.u_opacity, opacity);
  };
  // Non-instanced geometry: positions and normals from buffers 0 and 1.
  const auto bind_vertices = [&](const std::vector<Vec3f>& pos, const std::vector<Vec3f>& nrm) {
    glBindBuffer(GL_ARRAY_BUFFER, s.buffers[0]);
    glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(pos.size() * sizeof(Vec3f)), pos.data(), GL_STREAM_DRAW);
    glEnableVertexAttribArray(kPosition);
    glVertexAttribPointer(kPosition, 3, GL_FLOAT, GL_FALSE, sizeof(Vec3f), nullptr);
    glBindBuffer(GL_ARRAY_BUFFER, s.buffers[1]);
    glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(nrm.size() * sizeof(Vec3f)), nrm.data(), GL_STREAM_DRAW);
    glEnableVertexAttribArray(kNormal);
    glVertexAttribPointer(kNormal, 3, GL_FLOAT, GL_FALSE, sizeof(Vec3f), nullptr);
    glDisableVertexAttribArray(kSphere);
  };

  // 1. Opaque meshes (floor, obstacles), flat shaded.
  std::vector<Vec3f> pos, nrm;
  for (const Mesh& m : frame.meshes) {
    if (m.material != MeshMaterial::Diffuse || m.triangles.empty()) continue;
    flat_soup(m, pos, nrm);
    bind_vertices(pos, nrm);
    set_material(kDiffuse, m.albedo, 1.0f);
    glUniform1f(s.u_checker, m.checker ? m.checker_size : 0.0f);
    glDrawArrays(GL_TRIANGLES, 0, GLsizei(pos.size()));
  }
  glUniform1f(s.u_checker, 0.0f);

  // 2. Bubbles, bucketed by projected radius (pixels): point sprites below 2 px, else one
  // instanced draw per sphere tessellation.
  if (frame.bubble_count() > 0) {
    const Vec3f w = normalize(camera.target - camera.eye);
    const Vec3f u = normalize(cross(w, camera.up)), v = cross(u, w);
    const float px_per_slope = 0.5f * float(height) / std::tan(0.5f * camera.fov_y_deg * 3.14159265358979f / 180.0f);
    std::vector<float> buckets[4];
    for (std::size_t b = 0; b < frame.bubble_count(); ++b) {
      const float* q = &frame.bubbles[4 * b];
      const float depth = dot(Vec3f(q[0], q[1], q[2]) - camera.eye, w);
      if (depth + q[3] <= z_near) continue;  // wholly behind the near plane
      const float r_px = depth > q[3] ? q[3] / depth * px_per_slope : 1e9f;
      const int level = r_px < 2.0f && depth > z_near ? 0 : (r_px < 6.0f ? 1 : (r_px < 20.0f ? 2 : 3));
      buckets[level].insert(buckets[level].end(), q, q + 4);
    }
    if (lod) *lod = {buckets[0].size() / 4, buckets[1].size() / 4, buckets[2].size() / 4, buckets[3].size() / 4};
    set_material(kBubble, look.bubble_color, 1.0f);
    glUniform1f(s.u_px_per_slope, px_per_slope);
    glUniform3f(s.u_cam_u, u.x, u.y, u.z);
    glUniform3f(s.u_cam_v, v.x, v.y, v.z);
    glUniform3f(s.u_cam_w, w.x, w.y, w.z);
    glDisableVertexAttribArray(kNormal);
    glVertexAttrib3f(kNormal, 0.0f, 1.0f, 0.0f);
    for (int level = 0; level < 4; ++level) {
      if (buckets[level].empty()) continue;
      glBindBuffer(GL_ARRAY_BUFFER, s.buffers[2]);
      glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(buckets[level].size() * sizeof(float)), buckets[level].data(),
                   GL_STREAM_DRAW);
      glEnableVertexAttribArray(kSphere);
      glVertexAttribPointer(kSphere, 4, GL_FLOAT, GL_FALSE, 4 * sizeof(float), nullptr);
      const GLsizei count = GLsizei(buckets[level].size() / 4);
      if (level == 0) {
        glEnable(GL_PROGRAM_POINT_SIZE);
        glEnable(GL_POINT_SPRITE);  // gl_PointCoord in a compatibility context
        glUniform1i(s.u_instanced, 2);
        glUniform1i(s.u_sprite, 1);
        glDisableVertexAttribArray(kPosition);
        glVertexAttrib3f(kPosition, 0.0f, 0.0f, 0.0f);
        glDrawArrays(GL_POINTS, 0, count);
        glUniform1i(s.u_sprite, 0);
        glDisable(GL_POINT_SPRITE);
        glDisable(GL_PROGRAM_POINT_SIZE);
        continue;
      }
      glUniform1i(s.u_instanced, 1);
      glVertexAttribDivisor(kSphere, 1);
      const std::vector<Vec3f>& sphere = s.sphere_meshes[level];
      glBindBuffer(GL_ARRAY_BUFFER, s.buffers[3]);
      glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(sphere.size() * sizeof(Vec3f)), sphere.data(), GL_STREAM_DRAW);
      glEnableVertexAttribArray(kPosition);
      glVertexAttribPointer(kPosition, 3, GL_FLOAT, GL_FALSE, sizeof(Vec3f), nullptr);
      glDrawArraysInstanced(GL_TRIANGLES, 0, GLsizei(sphere.size()), count);
      glVertexAttribDivisor(kSphere, 0);
    }
    glDisableVertexAttribArray(kSphere);
    glUniform1i(s.u_instanced, 0);
  } else if (lod) {
    *lod = {};
  }

  // 3. Water: a depth-only pass, then colour blended over what lies behind, only on the
  // nearest water layer (depth equal), so every pixel sees one water surface.
  if (!water.indices.empty()) {
    bind_vertices(water.positions, water.normals);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, s.buffers[2]);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(water.indices.size() * sizeof(uint32_t)), water.indices.data(),
                 GL_STREAM_DRAW);
    set_material(kWater, look.water_color, look.water_opacity);
    glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
    glDrawElements(GL_TRIANGLES, GLsizei(water.indices.size()), GL_UNSIGNED_INT, nullptr);
    glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    glDepthFunc(GL_LEQUAL);
    glDepthMask(GL_FALSE);
    glEnable(GL_BLEND);
    glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ZERO, GL_ONE);
    glDrawElements(GL_TRIANGLES, GLsizei(water.indices.size()), GL_UNSIGNED_INT, nullptr);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, 0);
  }

  // 4. Glass (tank walls): faint panes over everything, not writing depth.
  glEnable(GL_BLEND);
  glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ZERO, GL_ONE);
  glDepthMask(GL_FALSE);
  glDepthFunc(GL_LESS);
  for (const Mesh& m : frame.meshes) {
    if (m.material != MeshMaterial::Glass || m.triangles.empty()) continue;
    flat_soup(m, pos, nrm);
    bind_vertices(pos, nrm);
    set_material(kGlass, look.glass_color, look.glass_opacity);
    glDrawArrays(GL_TRIANGLES, 0, GLsizei(pos.size()));
  }
  glDepthMask(GL_TRUE);
  glDisable(GL_BLEND);
  check_gl("drawing the preview");

  const std::vector<uint8_t> rgba = gl_.read_rgba();
  PreviewImage img;
  img.width = width;
  img.height = height;
  img.rgb.resize(std::size_t(width) * std::size_t(height) * 3);
  for (std::size_t i = 0, n = std::size_t(width) * std::size_t(height); i < n; ++i)
    for (int c = 0; c < 3; ++c) img.rgb[3 * i + std::size_t(c)] = rgba[4 * i + std::size_t(c)];
  return img;
}

}  // namespace bubbles::render
