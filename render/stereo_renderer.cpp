#include "render/stereo_renderer.h"

#include <GL/glcorearb.h>

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "render/scene_mesh.h"
#include "render/shaders.h"
#include "render/static_culling.h"

namespace pgt::render {
namespace {

// Every GL entry point the renderer uses, resolved through GlContext::proc_address so the
// same code runs on any context implementation (OSMesa now, EGL later).
#define PGT_GL_FUNCTIONS(X)                                     \
  X(PFNGLGETSTRINGPROC, GetString)                              \
  X(PFNGLGETERRORPROC, GetError)                                \
  X(PFNGLCREATESHADERPROC, CreateShader)                        \
  X(PFNGLSHADERSOURCEPROC, ShaderSource)                        \
  X(PFNGLCOMPILESHADERPROC, CompileShader)                      \
  X(PFNGLGETSHADERIVPROC, GetShaderiv)                          \
  X(PFNGLGETSHADERINFOLOGPROC, GetShaderInfoLog)                \
  X(PFNGLDELETESHADERPROC, DeleteShader)                        \
  X(PFNGLCREATEPROGRAMPROC, CreateProgram)                      \
  X(PFNGLATTACHSHADERPROC, AttachShader)                        \
  X(PFNGLLINKPROGRAMPROC, LinkProgram)                          \
  X(PFNGLGETPROGRAMIVPROC, GetProgramiv)                        \
  X(PFNGLGETPROGRAMINFOLOGPROC, GetProgramInfoLog)              \
  X(PFNGLDELETEPROGRAMPROC, DeleteProgram)                      \
  X(PFNGLUSEPROGRAMPROC, UseProgram)                            \
  X(PFNGLGETUNIFORMLOCATIONPROC, GetUniformLocation)            \
  X(PFNGLUNIFORMMATRIX4FVPROC, UniformMatrix4fv)                \
  X(PFNGLUNIFORMMATRIX3FVPROC, UniformMatrix3fv)                \
  X(PFNGLUNIFORM1FPROC, Uniform1f)                              \
  X(PFNGLUNIFORM2FPROC, Uniform2f)                              \
  X(PFNGLGENVERTEXARRAYSPROC, GenVertexArrays)                  \
  X(PFNGLBINDVERTEXARRAYPROC, BindVertexArray)                  \
  X(PFNGLDELETEVERTEXARRAYSPROC, DeleteVertexArrays)            \
  X(PFNGLGENBUFFERSPROC, GenBuffers)                            \
  X(PFNGLBINDBUFFERPROC, BindBuffer)                            \
  X(PFNGLBUFFERDATAPROC, BufferData)                            \
  X(PFNGLDELETEBUFFERSPROC, DeleteBuffers)                      \
  X(PFNGLENABLEVERTEXATTRIBARRAYPROC, EnableVertexAttribArray)  \
  X(PFNGLVERTEXATTRIBPOINTERPROC, VertexAttribPointer)          \
  X(PFNGLVERTEXATTRIBIPOINTERPROC, VertexAttribIPointer)        \
  X(PFNGLGENFRAMEBUFFERSPROC, GenFramebuffers)                  \
  X(PFNGLBINDFRAMEBUFFERPROC, BindFramebuffer)                  \
  X(PFNGLDELETEFRAMEBUFFERSPROC, DeleteFramebuffers)            \
  X(PFNGLFRAMEBUFFERRENDERBUFFERPROC, FramebufferRenderbuffer)  \
  X(PFNGLCHECKFRAMEBUFFERSTATUSPROC, CheckFramebufferStatus)    \
  X(PFNGLGENRENDERBUFFERSPROC, GenRenderbuffers)                \
  X(PFNGLBINDRENDERBUFFERPROC, BindRenderbuffer)                \
  X(PFNGLRENDERBUFFERSTORAGEPROC, RenderbufferStorage)          \
  X(PFNGLDELETERENDERBUFFERSPROC, DeleteRenderbuffers)          \
  X(PFNGLDRAWBUFFERSPROC, DrawBuffers)                          \
  X(PFNGLREADBUFFERPROC, ReadBuffer)                            \
  X(PFNGLREADPIXELSPROC, ReadPixels)                            \
  X(PFNGLPIXELSTOREIPROC, PixelStorei)                          \
  X(PFNGLVIEWPORTPROC, Viewport)                                \
  X(PFNGLENABLEPROC, Enable)                                    \
  X(PFNGLDISABLEPROC, Disable)                                  \
  X(PFNGLDEPTHFUNCPROC, DepthFunc)                              \
  X(PFNGLDEPTHMASKPROC, DepthMask)                              \
  X(PFNGLCLIPCONTROLPROC, ClipControl)                          \
  X(PFNGLCLEARBUFFERFVPROC, ClearBufferfv)                      \
  X(PFNGLCLEARBUFFERUIVPROC, ClearBufferuiv)                    \
  X(PFNGLDRAWARRAYSPROC, DrawArrays)                            \
  X(PFNGLMULTIDRAWARRAYSPROC, MultiDrawArrays)

struct Gl {
#define PGT_GL_MEMBER(type, name) type name = nullptr;
  PGT_GL_FUNCTIONS(PGT_GL_MEMBER)
#undef PGT_GL_MEMBER

  explicit Gl(const GlContext& context) {
#define PGT_GL_LOAD(type, name)                                                               \
  name = reinterpret_cast<type>(context.proc_address("gl" #name));                            \
  if (name == nullptr)                                                                        \
    throw RenderError("GL function gl" #name " is not available from " + context.description());
    PGT_GL_FUNCTIONS(PGT_GL_LOAD)
#undef PGT_GL_LOAD
  }
};

constexpr double kPi = 3.14159265358979323846;

// Eye geometry in scene coordinates (world minus the scene origin, z up).
struct Eye {
  Eigen::Matrix3d camera_to_world;  // columns: camera x (right), y (down), z (optical axis)
  Eigen::Vector3d centre;
};

Eye eye_of(const CameraRig& rig, const RigPose& pose, const Eigen::Vector2d& origin, bool right) {
  const double h = pose.heading_rad, p = (rig.pitch_deg + pose.pitch_deg) * kPi / 180.0;
  const Eigen::Vector3d forward(std::cos(h), std::sin(h), 0), up = Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d x_axis(std::sin(h), -std::cos(h), 0);  // ego x: right of forward
  // Pitch rotates the optical axis down about the x axis: z = cos p forward - sin p up,
  // y (image down) = -(cos p up + sin p forward).
  const Eigen::Vector3d z_axis = std::cos(p) * forward - std::sin(p) * up;
  const Eigen::Vector3d y_axis = -(std::cos(p) * up + std::sin(p) * forward);
  Eye eye;
  eye.camera_to_world.col(0) = x_axis;
  eye.camera_to_world.col(1) = y_axis;
  eye.camera_to_world.col(2) = z_axis;
  eye.centre = Eigen::Vector3d(pose.x - origin.x(), pose.y - origin.y(), rig.height_m);
  if (right) eye.centre += rig.baseline_m * x_axis;
  if (right && rig.right_rotation.any()) {
    // The rectification error, in the right camera's own axes: yaw about y (down), pitch about
    // x, roll about z; positive pitch tilts the optical axis down (as rig.pitch_deg does),
    // positive yaw turns it right, positive roll turns x toward y.
    const RightCameraRotation& e = rig.right_rotation;
    const Eigen::Matrix3d error = (Eigen::AngleAxisd(e.yaw_deg * kPi / 180.0, Eigen::Vector3d::UnitY()) *
                                   Eigen::AngleAxisd(-e.pitch_deg * kPi / 180.0, Eigen::Vector3d::UnitX()) *
                                   Eigen::AngleAxisd(e.roll_deg * kPi / 180.0, Eigen::Vector3d::UnitZ()))
                                      .toRotationMatrix();
    eye.camera_to_world = eye.camera_to_world * error;
  }
  return eye;
}

// Pinhole projection of camera coordinates (x right, y down, z forward) to clip space.
// x: ndc = 2 (u + 0.5) / width - 1 with u = cx + f X / Z (pixel-centre coordinates).
// y: ndc = 2 (v + 0.5) / height - 1, i.e. FLIPPED relative to GL's bottom-up convention, so
//    window row j is image row j and glReadPixels returns the top row first (OpenCV order).
// z: reversed depth with glClipControl(.., GL_ZERO_TO_ONE): depth = n (F - Z) / (Z (F - n)),
//    1 at the near plane, 0 at the far plane; float depth then keeps ~1e-7 relative precision
//    at every distance, and Z = n F / (depth (F - n) + n) recovers linear depth.
Eigen::Matrix4d projection(const CameraRig& rig) {
  const double w = rig.width, hgt = rig.height, f = rig.focal_px;
  const double n = rig.near_m, F = rig.far_m;
  Eigen::Matrix4d P = Eigen::Matrix4d::Zero();
  P(0, 0) = 2 * f / w;
  P(0, 2) = 2 * (rig.principal_u() + 0.5) / w - 1;
  P(1, 1) = 2 * f / hgt;
  P(1, 2) = 2 * (rig.principal_v() + 0.5) / hgt - 1;
  P(2, 2) = -n / (F - n);
  P(2, 3) = n * F / (F - n);
  P(3, 2) = 1;
  return P;
}

Eigen::Matrix4f view_projection(const CameraRig& rig, const Eye& eye) {
  Eigen::Matrix4d view = Eigen::Matrix4d::Identity();
  const Eigen::Matrix3d world_to_camera = eye.camera_to_world.transpose();
  view.topLeftCorner<3, 3>() = world_to_camera;
  view.topRightCorner<3, 1>() = -world_to_camera * eye.centre;
  return (projection(rig) * view).cast<float>();
}

GLuint compile(const Gl& gl, GLenum type, const char* source, const char* name) {
  const GLuint shader = gl.CreateShader(type);
  gl.ShaderSource(shader, 1, &source, nullptr);
  gl.CompileShader(shader);
  GLint ok = GL_FALSE;
  gl.GetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (ok != GL_TRUE) {
    char log[4096] = {};
    gl.GetShaderInfoLog(shader, sizeof(log), nullptr, log);
    gl.DeleteShader(shader);
    throw RenderError(std::string("shader ") + name + " does not compile: " + log);
  }
  return shader;
}

GLuint link(const Gl& gl, const char* vertex, const char* fragment, const char* name) {
  const GLuint vs = compile(gl, GL_VERTEX_SHADER, vertex, name);
  const GLuint fs = compile(gl, GL_FRAGMENT_SHADER, fragment, name);
  const GLuint program = gl.CreateProgram();
  gl.AttachShader(program, vs);
  gl.AttachShader(program, fs);
  gl.LinkProgram(program);
  gl.DeleteShader(vs);
  gl.DeleteShader(fs);
  GLint ok = GL_FALSE;
  gl.GetProgramiv(program, GL_LINK_STATUS, &ok);
  if (ok != GL_TRUE) {
    char log[4096] = {};
    gl.GetProgramInfoLog(program, sizeof(log), nullptr, log);
    gl.DeleteProgram(program);
    throw RenderError(std::string("program ") + name + " does not link: " + log);
  }
  return program;
}

void check_gl(const Gl& gl, const char* step) {
  const GLenum error = gl.GetError();
  if (error != GL_NO_ERROR) {
    std::ostringstream s;
    s << "GL error 0x" << std::hex << error << " during " << step;
    throw RenderError(s.str());
  }
}

Eigen::Vector2d scene_origin(const World& world) {
  const Eigen::AlignedBox2d box = mesh::ground_bounds(world);
  if (box.isEmpty()) return Eigen::Vector2d::Zero();
  return box.center();
}

}  // namespace

std::optional<params::ParameterError> validate(const CameraRig& rig) {
  using params::ParameterError;
  for (const auto& [name, pixels] : {std::pair<const char*, int>{"CameraRig.width", rig.width}, {"CameraRig.height", rig.height}}) {
    if (pixels <= 0) return ParameterError{name, "must be > 0 pixels"};
    if (pixels > 16384) return ParameterError{name, "must be <= 16384 pixels"};
  }
  if (!(rig.focal_px > 0)) return ParameterError{"CameraRig.focal_px", "must be > 0"};
  if (!(rig.baseline_m > 0)) return ParameterError{"CameraRig.baseline_m", "must be > 0"};
  if (!(rig.height_m > 0)) return ParameterError{"CameraRig.height_m", "must be > 0 (the camera is above the road)"};
  if (!(std::abs(rig.pitch_deg) < 89)) return ParameterError{"CameraRig.pitch_deg", "must be within (-89, 89) degrees"};
  const std::pair<const char*, double> angles[] = {{"pitch_deg", rig.right_rotation.pitch_deg},
                                                   {"yaw_deg", rig.right_rotation.yaw_deg},
                                                   {"roll_deg", rig.right_rotation.roll_deg}};
  for (const auto& [name, angle] : angles)
    if (!(std::abs(angle) <= 10))
      return ParameterError{std::string("CameraRig.right_rotation.") + name, "must be within [-10, 10] degrees"};
  if (!(rig.near_m > 0)) return ParameterError{"CameraRig.near_m", "must be > 0"};
  if (!(rig.far_m > rig.near_m)) return ParameterError{"CameraRig.far_m", "must be > near_m"};
  return std::nullopt;
}

struct StereoRenderer::Impl {
  CameraRig rig;
  Eigen::Vector2d origin;
  std::unique_ptr<GlContext> context;
  Gl gl;
  GLuint scene_program = 0, sky_program = 0;
  GLint scene_view_projection = -1, sky_camera_to_world = -1, sky_principal = -1, sky_focal = -1;
  GLuint static_vao = 0, static_vbo = 0, actor_vao = 0, actor_vbo = 0, sky_vao = 0;
  GLsizei static_count = 0;
  std::vector<mesh::StaticBlock> static_blocks;  // drawn only where they can reach the image
  std::vector<GLint> run_first;                   // reused between frames
  std::vector<GLsizei> run_count;
  // Left eye: grey (R8), ids (R32UI), depth (32F); right eye: grey and depth.
  GLuint fbo[2] = {0, 0};
  GLuint renderbuffers[5] = {0, 0, 0, 0, 0};
  std::vector<mesh::Vertex> actor_vertices;  // reused between frames

  Impl(const CameraRig& r, const World& world, std::unique_ptr<GlContext> c)
      : rig(r), origin(scene_origin(world)), context(std::move(c)), gl(*context) {
    context->make_current();
    scene_program = link(gl, shaders::kSceneVertex, shaders::kSceneFragment, "scene");
    sky_program = link(gl, shaders::kSkyVertex, shaders::kSkyFragment, "sky");
    scene_view_projection = gl.GetUniformLocation(scene_program, "u_view_projection");
    sky_camera_to_world = gl.GetUniformLocation(sky_program, "u_camera_to_world");
    sky_principal = gl.GetUniformLocation(sky_program, "u_principal");
    sky_focal = gl.GetUniformLocation(sky_program, "u_focal");

    const std::vector<mesh::Vertex> scene = mesh::build_static_scene(world, origin);
    static_count = static_cast<GLsizei>(scene.size());
    static_blocks = mesh::make_static_blocks(scene);
    make_vertex_array(static_vao, static_vbo);
    gl.BindBuffer(GL_ARRAY_BUFFER, static_vbo);
    gl.BufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(scene.size() * sizeof(mesh::Vertex)),
                  scene.data(), GL_STATIC_DRAW);
    make_vertex_array(actor_vao, actor_vbo);
    gl.GenVertexArrays(1, &sky_vao);  // core profile: drawing needs a bound VAO

    gl.GenRenderbuffers(5, renderbuffers);
    const GLenum formats[5] = {GL_R8, GL_R32UI, GL_DEPTH_COMPONENT32F, GL_R8, GL_DEPTH_COMPONENT32F};
    for (int i = 0; i < 5; ++i) {
      gl.BindRenderbuffer(GL_RENDERBUFFER, renderbuffers[i]);
      gl.RenderbufferStorage(GL_RENDERBUFFER, formats[i], rig.width, rig.height);
    }
    gl.GenFramebuffers(2, fbo);
    gl.BindFramebuffer(GL_FRAMEBUFFER, fbo[0]);
    gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, renderbuffers[0]);
    gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT1, GL_RENDERBUFFER, renderbuffers[1]);
    gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, renderbuffers[2]);
    const GLenum left_buffers[2] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1};
    gl.DrawBuffers(2, left_buffers);
    check_framebuffer("left eye");
    gl.BindFramebuffer(GL_FRAMEBUFFER, fbo[1]);
    gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, renderbuffers[3]);
    gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, renderbuffers[4]);
    const GLenum right_buffers[1] = {GL_COLOR_ATTACHMENT0};
    gl.DrawBuffers(1, right_buffers);
    check_framebuffer("right eye");

    gl.ClipControl(GL_LOWER_LEFT, GL_ZERO_TO_ONE);
    gl.PixelStorei(GL_PACK_ALIGNMENT, 1);
    check_gl(gl, "renderer setup");
  }

  ~Impl() {
    try {
      context->make_current();
    } catch (const RenderError&) {
      return;  // the context goes away with its objects anyway
    }
    gl.DeleteFramebuffers(2, fbo);
    gl.DeleteRenderbuffers(5, renderbuffers);
    const GLuint vaos[3] = {static_vao, actor_vao, sky_vao};
    gl.DeleteVertexArrays(3, vaos);
    const GLuint vbos[2] = {static_vbo, actor_vbo};
    gl.DeleteBuffers(2, vbos);
    gl.DeleteProgram(scene_program);
    gl.DeleteProgram(sky_program);
  }
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;

  void check_framebuffer(const char* which) {
    const GLenum status = gl.CheckFramebufferStatus(GL_FRAMEBUFFER);
    if (status != GL_FRAMEBUFFER_COMPLETE) {
      std::ostringstream s;
      s << "framebuffer of the " << which << " is incomplete (status 0x" << std::hex << status << ")";
      throw RenderError(s.str());
    }
  }

  void make_vertex_array(GLuint& vao, GLuint& vbo) {
    gl.GenVertexArrays(1, &vao);
    gl.GenBuffers(1, &vbo);
    gl.BindVertexArray(vao);
    gl.BindBuffer(GL_ARRAY_BUFFER, vbo);
    const GLsizei stride = sizeof(mesh::Vertex);
    auto at = [](std::size_t offset) { return reinterpret_cast<const void*>(offset); };
    for (GLuint i = 0; i < 6; ++i) gl.EnableVertexAttribArray(i);
    gl.VertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, stride, at(offsetof(mesh::Vertex, position)));
    gl.VertexAttribPointer(1, 2, GL_FLOAT, GL_FALSE, stride, at(offsetof(mesh::Vertex, texcoord)));
    gl.VertexAttribPointer(2, 1, GL_FLOAT, GL_FALSE, stride, at(offsetof(mesh::Vertex, albedo)));
    gl.VertexAttribPointer(3, 1, GL_FLOAT, GL_FALSE, stride, at(offsetof(mesh::Vertex, contrast)));
    gl.VertexAttribIPointer(4, 1, GL_UNSIGNED_INT, stride, at(offsetof(mesh::Vertex, seed)));
    gl.VertexAttribIPointer(5, 1, GL_UNSIGNED_INT, stride, at(offsetof(mesh::Vertex, id)));
    gl.BindVertexArray(0);
  }

  void draw_eye(const Eye& eye, int index, GLsizei actor_count) {
    gl.BindFramebuffer(GL_FRAMEBUFFER, fbo[index]);
    gl.Viewport(0, 0, rig.width, rig.height);
    gl.Enable(GL_DEPTH_TEST);
    gl.DepthMask(GL_TRUE);  // clears obey the depth mask
    const GLfloat far_depth = 0.0f, black[4] = {0, 0, 0, 0};
    const GLuint no_id[4] = {0, 0, 0, 0};
    gl.ClearBufferfv(GL_DEPTH, 0, &far_depth);
    gl.ClearBufferfv(GL_COLOR, 0, black);
    if (index == 0) gl.ClearBufferuiv(GL_COLOR, 1, no_id);

    // Nearest things first (actors, then markings, road, ground), so hidden fragments fail
    // the early depth test instead of being shaded.
    gl.DepthFunc(GL_GREATER);
    gl.UseProgram(scene_program);
    const Eigen::Matrix4f vp = view_projection(rig, eye);
    gl.UniformMatrix4fv(scene_view_projection, 1, GL_FALSE, vp.data());
    if (actor_count > 0) {
      gl.BindVertexArray(actor_vao);
      gl.DrawArrays(GL_TRIANGLES, 0, actor_count);
    }
    if (static_count > 0) {
      run_first.clear();
      run_count.clear();
      for (const auto& [first, count] : mesh::visible_runs(static_blocks, vp.cast<double>())) {
        run_first.push_back(first);
        run_count.push_back(count);
      }
      gl.BindVertexArray(static_vao);
      if (!run_first.empty())
        gl.MultiDrawArrays(GL_TRIANGLES, run_first.data(), run_count.data(), static_cast<GLsizei>(run_first.size()));
    }
    // Sky last, only where the depth is still the cleared far value.
    gl.DepthFunc(GL_GEQUAL);
    gl.DepthMask(GL_FALSE);
    gl.UseProgram(sky_program);
    const Eigen::Matrix3f c2w = eye.camera_to_world.cast<float>();
    gl.UniformMatrix3fv(sky_camera_to_world, 1, GL_FALSE, c2w.data());
    gl.Uniform2f(sky_principal, static_cast<float>(rig.principal_u()), static_cast<float>(rig.principal_v()));
    gl.Uniform1f(sky_focal, static_cast<float>(rig.focal_px));
    gl.BindVertexArray(sky_vao);
    gl.DrawArrays(GL_TRIANGLES, 0, 3);
    gl.BindVertexArray(0);
  }

  void render(const RigPose& pose, const std::vector<ActorBox>& actors, StereoFrame& frame) {
    actor_vertices.clear();
    for (const ActorBox& actor : actors) mesh::append_actor(actor_vertices, actor, origin);
    context->make_current();

    const auto actor_count = static_cast<GLsizei>(actor_vertices.size());
    gl.BindBuffer(GL_ARRAY_BUFFER, actor_vbo);
    gl.BufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(actor_vertices.size() * sizeof(mesh::Vertex)),
                  actor_vertices.empty() ? nullptr : actor_vertices.data(), GL_STREAM_DRAW);
    draw_eye(eye_of(rig, pose, origin, false), 0, actor_count);
    draw_eye(eye_of(rig, pose, origin, true), 1, actor_count);

    frame.width = rig.width;
    frame.height = rig.height;
    frame.body_pitch_deg = pose.pitch_deg;
    const std::size_t n = static_cast<std::size_t>(rig.width) * static_cast<std::size_t>(rig.height);
    frame.left.resize(n);
    frame.right.resize(n);
    frame.depth.resize(n);
    frame.ids.resize(n);
    gl.BindFramebuffer(GL_READ_FRAMEBUFFER, fbo[0]);
    gl.ReadBuffer(GL_COLOR_ATTACHMENT0);
    gl.ReadPixels(0, 0, rig.width, rig.height, GL_RED, GL_UNSIGNED_BYTE, frame.left.data());
    gl.ReadBuffer(GL_COLOR_ATTACHMENT1);
    gl.ReadPixels(0, 0, rig.width, rig.height, GL_RED_INTEGER, GL_UNSIGNED_INT, frame.ids.data());
    gl.ReadPixels(0, 0, rig.width, rig.height, GL_DEPTH_COMPONENT, GL_FLOAT, frame.depth.data());
    gl.BindFramebuffer(GL_READ_FRAMEBUFFER, fbo[1]);
    gl.ReadBuffer(GL_COLOR_ATTACHMENT0);
    gl.ReadPixels(0, 0, rig.width, rig.height, GL_RED, GL_UNSIGNED_BYTE, frame.right.data());
    check_gl(gl, "frame rendering");

    // Reversed depth back to linear Z (see projection()); 0 is the cleared far value: sky.
    const double nf = rig.near_m * rig.far_m, span = rig.far_m - rig.near_m;
    for (float& d : frame.depth) {
      d = d > 0.0f ? static_cast<float>(nf / (static_cast<double>(d) * span + rig.near_m))
                   : std::numeric_limits<float>::infinity();
    }
  }
};

namespace {
std::unique_ptr<GlContext> checked_default_context(const CameraRig& rig) {
  if (auto error = validate(rig)) throw std::invalid_argument(error->text());
  return create_default_gl_context();
}
}  // namespace

StereoRenderer::StereoRenderer(const CameraRig& rig, const World& world)
    : StereoRenderer(rig, world, checked_default_context(rig)) {}

StereoRenderer::StereoRenderer(const CameraRig& rig, const World& world, std::unique_ptr<GlContext> context) {
  if (auto error = validate(rig)) throw std::invalid_argument(error->text());
  if (!context) throw RenderError("StereoRenderer needs a GL context (got none)");
  impl_ = std::make_unique<Impl>(rig, world, std::move(context));
}

StereoRenderer::~StereoRenderer() = default;
StereoRenderer::StereoRenderer(StereoRenderer&&) noexcept = default;
StereoRenderer& StereoRenderer::operator=(StereoRenderer&&) noexcept = default;

StereoFrame StereoRenderer::render(const RigPose& pose, const std::vector<ActorBox>& actors) {
  StereoFrame frame;
  impl_->render(pose, actors, frame);
  return frame;
}

void StereoRenderer::render_into(const RigPose& pose, const std::vector<ActorBox>& actors, StereoFrame& frame) {
  impl_->render(pose, actors, frame);
}

const CameraRig& StereoRenderer::rig() const { return impl_->rig; }

std::string StereoRenderer::context_description() const {
  impl_->context->make_current();
  const auto* renderer = reinterpret_cast<const char*>(impl_->gl.GetString(GL_RENDERER));
  return impl_->context->description() + (renderer ? std::string(" (") + renderer + ")" : std::string());
}

}  // namespace pgt::render
