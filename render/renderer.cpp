// The OSMesa renderer: context, shaders, meshes and one frame per call (the camera model is
// camera_model.cpp, the fat's mesh fat_mesh.cpp).
#include "retractbench/render/renderer.h"

// OSMesa exports the core GL entry points itself, so no loader is needed; never link libGL
// before it (GLVND's libGL would resolve gl* with no current context: docs/exposure.md, Pitfalls).
#define GL_GLEXT_PROTOTYPES 1
#include <GL/osmesa.h>
#include <GL/gl.h>
#include <GL/glext.h>

#include <opencv2/core.hpp>

#include <Eigen/Geometry>
#include <cmath>
#include <tuple>
#include <string>
#include <utility>

#include "retractbench/common/error.h"
#include "retractbench/common/validate.h"

namespace rb {

namespace {

constexpr const char* kVertexShader = R"(#version 330 core
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
uniform mat4 u_clip_from_world;
uniform mat4 u_world_from_model;
uniform mat3 u_normal_matrix;
out vec3 v_normal;
void main() {
  v_normal = u_normal_matrix * a_normal;
  gl_Position = u_clip_from_world * (u_world_from_model * vec4(a_position, 1.0));
}
)";

// Headlight Lambert shading, two-sided (abs) because the fat is seen from both sides. Shading
// only scales the colour, so hue and saturation survive for the HSV mask.
constexpr const char* kFragmentShader = R"(#version 330 core
in vec3 v_normal;
uniform vec3 u_colour;
uniform float u_ambient;
uniform vec3 u_light;
out vec4 o_colour;
void main() {
  float lambert = abs(dot(normalize(v_normal), u_light));
  o_colour = vec4(u_colour * (u_ambient + (1.0 - u_ambient) * lambert), 1.0);
}
)";

GLuint Compile(GLenum type, const char* source) {
  const GLuint s = glCreateShader(type);
  glShaderSource(s, 1, &source, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048] = {};
    glGetShaderInfoLog(s, sizeof log, nullptr, log);
    glDeleteShader(s);
    throw Error(std::string("renderer: shader compilation failed: ") + log);
  }
  return s;
}

// Interleaved position + normal, the layout of every mesh we draw.
struct Mesh {
  GLuint vao = 0, vbo = 0, ebo = 0;  // ebo only for indexed meshes
  GLsizei count = 0;                 // vertices, or indices when indexed
};

void Upload(Mesh& mesh, const std::vector<float>& interleaved, GLenum usage) {
  glBindVertexArray(mesh.vao);
  glBindBuffer(GL_ARRAY_BUFFER, mesh.vbo);
  glBufferData(GL_ARRAY_BUFFER, interleaved.size() * sizeof(float), interleaved.data(), usage);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), nullptr);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float),
                        reinterpret_cast<void*>(3 * sizeof(float)));
  mesh.count = static_cast<GLsizei>(interleaved.size() / 6);
}

void UploadIndexed(Mesh& mesh, const std::vector<float>& interleaved,
                   const std::vector<unsigned>& indices) {
  Upload(mesh, interleaved, GL_STATIC_DRAW);
  glGenBuffers(1, &mesh.ebo);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, mesh.ebo);  // recorded in the bound VAO
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, indices.size() * sizeof(unsigned), indices.data(),
               GL_STATIC_DRAW);
  mesh.count = static_cast<GLsizei>(indices.size());
}

struct Target {
  GLuint fbo = 0, colour = 0, depth = 0;
  int width = 0, height = 0;
};

void Draw(const Mesh& mesh) {
  glBindVertexArray(mesh.vao);
  if (mesh.ebo) {
    glDrawElements(GL_TRIANGLES, mesh.count, GL_UNSIGNED_INT, nullptr);
  } else {
    glDrawArrays(GL_TRIANGLES, 0, mesh.count);
  }
}

// Unit sphere as an indexed mesh (normals equal positions). Indexed, because llvmpipe's cost at
// this image size is mostly vertex work and shared vertices are shaded once.
void UnitSphere(int slices, int stacks, std::vector<float>* interleaved,
                std::vector<unsigned>* indices) {
  for (int j = 0; j <= stacks; ++j) {
    for (int i = 0; i <= slices; ++i) {
      const double theta = M_PI * j / stacks, phi = 2 * M_PI * i / slices;
      const float p[3] = {float(std::sin(theta) * std::cos(phi)),
                          float(std::sin(theta) * std::sin(phi)), float(std::cos(theta))};
      interleaved->insert(interleaved->end(), p, p + 3);
      interleaved->insert(interleaved->end(), p, p + 3);
    }
  }
  auto at = [slices](int i, int j) { return unsigned(j * (slices + 1) + i); };
  for (int j = 0; j < stacks; ++j) {
    for (int i = 0; i < slices; ++i) {
      if (j > 0) indices->insert(indices->end(), {at(i, j), at(i, j + 1), at(i + 1, j)});
      if (j < stacks - 1) {
        indices->insert(indices->end(), {at(i + 1, j), at(i, j + 1), at(i + 1, j + 1)});
      }
    }
  }
}

}  // namespace

struct Renderer::Impl {
  Scene scene;
  RenderOptions options;
  CameraModel camera;
  double fat_thickness;
  OSMesaContext context = nullptr;
  // OSMesa needs a window buffer to make the context current; frames go to our own FBOs.
  std::vector<unsigned char> buffer;
  int current_width = 0, current_height = 0;  // the buffer's image size
  GLuint program = 0;
  GLint u_clip = -1, u_model = -1, u_normal = -1, u_colour = -1, u_ambient = -1, u_light = -1;
  Mesh kidney_mesh, tumour_mesh, fat;
  Target static_scene, frame;  // kidney + tumour from the scene camera; the frame being drawn
  bool static_ready = false;
  cv::Mat without_fat;  // cache of RenderWithoutFat()
  std::vector<float> fat_scratch;

  Impl(const Scene& s, const RenderOptions& o)
      : scene(s),
        options(o),
        camera(s.camera),
        fat_thickness(o.fat_thickness < 0 ? s.fat.thickness : o.fat_thickness) {}

  ~Impl() {
    if (!context) return;
    // Never throws: if the context cannot be made current, destroying it frees its objects.
    if (OSMesaMakeCurrent(context, buffer.data(), GL_UNSIGNED_BYTE, current_width,
                          current_height)) {
      DeleteTarget(static_scene);
      DeleteTarget(frame);
      for (Mesh* m : {&kidney_mesh, &tumour_mesh, &fat}) {
        glDeleteBuffers(1, &m->vbo);
        glDeleteBuffers(1, &m->ebo);
        glDeleteVertexArrays(1, &m->vao);
      }
      glDeleteProgram(program);
    }
    OSMesaDestroyContext(context);
  }

  void MakeCurrent(int width, int height) {
    // Re-binding costs a framebuffer rebuild in Mesa; skip it when nothing changed.
    if (OSMesaGetCurrentContext() == context && width == current_width &&
        height == current_height) {
      return;
    }
    buffer.resize(size_t(width) * height * 4);
    if (!OSMesaMakeCurrent(context, buffer.data(), GL_UNSIGNED_BYTE, width, height)) {
      throw Error("renderer: OSMesaMakeCurrent failed");
    }
    current_width = width;
    current_height = height;
  }

  void Init() {
    // Core 3.3 gives Mesa's 4.5 core profile on llvmpipe; 4.6 is refused by Mesa 22.3.
    const int attributes[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 24,
                              OSMESA_STENCIL_BITS, 0, OSMESA_PROFILE, OSMESA_CORE_PROFILE,
                              OSMESA_CONTEXT_MAJOR_VERSION, 3, OSMESA_CONTEXT_MINOR_VERSION, 3, 0};
    context = OSMesaCreateContextAttribs(attributes, nullptr);
    if (!context) throw Error("renderer: OSMesa could not create a GL 3.3 core context");
    MakeCurrent(scene.camera.width, scene.camera.height);
    if (!glGetString(GL_VERSION)) {
      throw Error("renderer: no GL context after OSMesaMakeCurrent (is libGL linked before "
                  "libOSMesa? see docs/exposure.md, Pitfalls)");
    }
    const GLuint vs = Compile(GL_VERTEX_SHADER, kVertexShader);
    const GLuint fs = Compile(GL_FRAGMENT_SHADER, kFragmentShader);
    program = glCreateProgram();
    glAttachShader(program, vs);
    glAttachShader(program, fs);
    glLinkProgram(program);
    glDeleteShader(vs);
    glDeleteShader(fs);
    GLint ok = 0;
    glGetProgramiv(program, GL_LINK_STATUS, &ok);
    if (!ok) throw Error("renderer: shader program failed to link");
    u_clip = glGetUniformLocation(program, "u_clip_from_world");
    u_model = glGetUniformLocation(program, "u_world_from_model");
    u_normal = glGetUniformLocation(program, "u_normal_matrix");
    u_colour = glGetUniformLocation(program, "u_colour");
    u_ambient = glGetUniformLocation(program, "u_ambient");
    u_light = glGetUniformLocation(program, "u_light");
    for (Mesh* m : {&kidney_mesh, &tumour_mesh, &fat}) {
      glGenVertexArrays(1, &m->vao);
      glGenBuffers(1, &m->vbo);
    }
    for (auto [mesh, slices, stacks] :
         {std::tuple{&kidney_mesh, options.kidney_slices, options.kidney_stacks},
          std::tuple{&tumour_mesh, options.tumour_slices, options.tumour_stacks}}) {
      if (slices < 3 || stacks < 2) throw Error("renderer: sphere tessellation too coarse");
      std::vector<float> vertices;
      std::vector<unsigned> indices;
      UnitSphere(slices, stacks, &vertices, &indices);
      UploadIndexed(*mesh, vertices, indices);
    }
  }

  // Draws a unit-sphere mesh mapped to an axis-aligned ellipsoid.
  void DrawEllipsoid(const Mesh& sphere, const Eigen::Vector3d& centre, const Eigen::Vector3d& semi_axes,
                     const Eigen::Vector3f& rgb, float ambient) {
    Eigen::Matrix4f model = Eigen::Matrix4f::Identity();
    model.block<3, 3>(0, 0) = semi_axes.cast<float>().asDiagonal();
    model.block<3, 1>(0, 3) = centre.cast<float>();
    // Normals transform with the inverse transpose of the scaling.
    const Eigen::Matrix3f normal = semi_axes.cwiseInverse().cast<float>().asDiagonal();
    glUniformMatrix4fv(u_model, 1, GL_FALSE, model.data());
    glUniformMatrix3fv(u_normal, 1, GL_FALSE, normal.data());
    glUniform3fv(u_colour, 1, rgb.data());
    glUniform1f(u_ambient, ambient);
    Draw(sphere);
  }

  void DrawFat(const FatSurface& surface) {
    const FatMesh mesh = BuildFatMesh(surface, fat_thickness);
    fat_scratch.clear();
    fat_scratch.reserve(mesh.vertices.size() * 6);
    for (size_t i = 0; i < mesh.vertices.size(); ++i) {
      fat_scratch.insert(fat_scratch.end(), mesh.vertices[i].data(), mesh.vertices[i].data() + 3);
      fat_scratch.insert(fat_scratch.end(), mesh.normals[i].data(), mesh.normals[i].data() + 3);
    }
    Upload(fat, fat_scratch, GL_STREAM_DRAW);
    const Eigen::Matrix4f identity = Eigen::Matrix4f::Identity();
    const Eigen::Matrix3f identity3 = Eigen::Matrix3f::Identity();
    glUniformMatrix4fv(u_model, 1, GL_FALSE, identity.data());
    glUniformMatrix3fv(u_normal, 1, GL_FALSE, identity3.data());
    glUniform3fv(u_colour, 1, options.fat_rgb.data());
    glUniform1f(u_ambient, options.ambient);
    Draw(fat);
  }

  // (Re)creates an offscreen target of the given size. Our own framebuffers, not OSMesa's
  // window buffer, so that colour and depth formats match exactly for the static-scene blit.
  void EnsureTarget(Target& t, int width, int height) {
    if (t.fbo && t.width == width && t.height == height) return;
    DeleteTarget(t);
    glGenFramebuffers(1, &t.fbo);
    glGenRenderbuffers(1, &t.colour);
    glGenRenderbuffers(1, &t.depth);
    glBindRenderbuffer(GL_RENDERBUFFER, t.colour);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, width, height);
    glBindRenderbuffer(GL_RENDERBUFFER, t.depth);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, width, height);
    glBindFramebuffer(GL_FRAMEBUFFER, t.fbo);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, t.colour);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, t.depth);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
      throw Error("renderer: offscreen framebuffer incomplete");
    }
    t.width = width;
    t.height = height;
  }

  static void DeleteTarget(Target& t) {
    glDeleteFramebuffers(1, &t.fbo);
    glDeleteRenderbuffers(1, &t.colour);
    glDeleteRenderbuffers(1, &t.depth);
    t = Target{};
  }

  // Program state for a viewpoint; the depth range is set around the scene: near at a tenth of
  // the viewing distance keeps 24-bit depth fine enough to separate the fat from the tumour it
  // rests on (~1 mm apart at ~9 cm).
  void BeginView(const Camera& cam, const CameraModel& model) {
    glViewport(0, 0, cam.width, cam.height);
    glEnable(GL_DEPTH_TEST);
    glDisable(GL_CULL_FACE);  // the fat is seen from both sides
    glUseProgram(program);
    const double dist = (cam.look_at - cam.position).norm();
    const Eigen::Matrix4f clip = model.ClipFromWorld(std::max(0.1 * dist, 1e-3), 10 * dist + 1.0);
    glUniformMatrix4fv(u_clip, 1, GL_FALSE, clip.data());
    // Headlight slightly above the camera: the surfaces facing the camera are brightest.
    const Eigen::Vector3f light = (-model.forward() + 0.3 * cam.up).normalized().cast<float>();
    glUniform3fv(u_light, 1, light.data());
  }

  void DrawStatic() {
    const Eigen::Vector3f& bg = options.background_rgb;
    glClearColor(bg.x(), bg.y(), bg.z(), 1.0f);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    DrawEllipsoid(kidney_mesh, scene.kidney.centre, scene.kidney.semi_axes, options.kidney_rgb,
                  options.ambient);
    DrawEllipsoid(tumour_mesh, scene.tumour.centre, Eigen::Vector3d::Constant(scene.tumour.radius),
                  options.tumour_rgb, options.tumour_ambient);
  }

  cv::Mat Render(const FatSurface& surface, const RenderExtras& extras) {
    const Camera& cam = extras.camera ? *extras.camera : scene.camera;
    const CameraModel model = extras.camera ? CameraModel(cam) : camera;
    MakeCurrent(scene.camera.width, scene.camera.height);
    EnsureTarget(frame, cam.width, cam.height);
    if (!extras.camera) {
      // Kidney and tumour are rigid and the scene camera fixed: draw them once, then start every
      // frame from a copy of that colour and depth. Most of llvmpipe's time per frame is
      // triangle setup, and the two tessellated spheres are most of the triangles.
      if (!static_ready) {
        EnsureTarget(static_scene, cam.width, cam.height);
        BeginView(cam, model);
        DrawStatic();
        static_ready = true;
      }
      glBindFramebuffer(GL_READ_FRAMEBUFFER, static_scene.fbo);
      glBindFramebuffer(GL_DRAW_FRAMEBUFFER, frame.fbo);
      glBlitFramebuffer(0, 0, cam.width, cam.height, 0, 0, cam.width, cam.height,
                        GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT, GL_NEAREST);
      glBindFramebuffer(GL_FRAMEBUFFER, frame.fbo);
      BeginView(cam, model);
    } else {
      glBindFramebuffer(GL_FRAMEBUFFER, frame.fbo);
      BeginView(cam, model);
      DrawStatic();
    }
    if (extras.tool_tip) {
      const double r = options.tool_radius;
      DrawEllipsoid(tumour_mesh, *extras.tool_tip, Eigen::Vector3d::Constant(r), options.tool_rgb,
                    options.ambient);
      // The shaft: a long thin ellipsoid standing on the tip (the PSM's orientation is fixed).
      DrawEllipsoid(tumour_mesh, *extras.tool_tip + Eigen::Vector3d(0, 0, 12 * r),
                    Eigen::Vector3d(0.6 * r, 0.6 * r, 12 * r), options.tool_rgb, options.ambient);
    }
    if (!surface.triangles.empty()) DrawFat(surface);

    // GL rows are bottom-up: read BGR straight into the image and flip it upright.
    cv::Mat bgr(cam.height, cam.width, CV_8UC3);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, cam.width, cam.height, GL_BGR, GL_UNSIGNED_BYTE, bgr.data);
    cv::flip(bgr, bgr, 0);
    return bgr;
  }
};

Renderer::Renderer(const Scene& scene, const RenderOptions& options)
    : impl_(std::make_unique<Impl>(scene, CheckValid(options, "render options"))) {
  impl_->Init();
}
Renderer::~Renderer() = default;
Renderer::Renderer(Renderer&&) noexcept = default;
Renderer& Renderer::operator=(Renderer&&) noexcept = default;

cv::Mat Renderer::Render(const FatSurface& fat, const RenderExtras& extras) {
  return impl_->Render(fat, extras);
}
const cv::Mat& Renderer::RenderWithoutFat() {
  if (impl_->without_fat.empty()) impl_->without_fat = impl_->Render(FatSurface{}, {});
  return impl_->without_fat;
}
const Scene& Renderer::scene() const { return impl_->scene; }
const RenderOptions& Renderer::options() const { return impl_->options; }
const CameraModel& Renderer::camera() const { return impl_->camera; }
double Renderer::fat_thickness() const { return impl_->fat_thickness; }

}  // namespace rb
