#pragma once

// The one seam between the renderer and the platform's way of getting an OpenGL context.
// OSMesa implements it now (gl_context_osmesa.cpp); OSMesa is gone from Mesa 25.1, so an
// EGL-surfaceless implementation is expected to replace it behind this same interface.
// This header deliberately includes no GL headers.

#include <memory>
#include <string>

namespace pgt::render {

// What the renderer needs from a context: make it current on the calling thread, and
// resolve GL entry points by name. The renderer draws into its own framebuffer objects,
// so the context's default framebuffer may be tiny.
class GlContext {
 public:
  using Proc = void (*)();

  virtual ~GlContext() = default;
  // Makes the context current on the calling thread; throws RenderError on failure.
  virtual void make_current() = 0;
  // Address of the GL function `name` (e.g. "glCreateShader"), or nullptr when unknown.
  virtual Proc proc_address(const char* name) const = 0;
  // One line for messages, e.g. "OSMesa, OpenGL 4.5 core".
  virtual std::string description() const = 0;
};

struct GlContextOptions {
  // Requested core-profile version. The renderer needs 4.5 (glClipControl for a [0,1]
  // depth range); Mesa 22.3's OSMesa gives 4.5 and refuses 4.6.
  int major_version = 4;
  int minor_version = 5;
};

// An OSMesa (llvmpipe) core-profile context. Throws RenderError when OSMesa cannot create
// or bind it (broken driver, impossible version request).
std::unique_ptr<GlContext> create_osmesa_context(const GlContextOptions& options = {});

// The platform's default context (OSMesa today).
std::unique_ptr<GlContext> create_default_gl_context(const GlContextOptions& options = {});

}  // namespace pgt::render
