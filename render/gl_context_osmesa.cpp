// The OSMesa implementation of GlContext: the only file that includes OSMesa's header.
#include <GL/osmesa.h>

#include <string>
#include <vector>

#include "render/gl_context.h"
#include "render/render_error.h"

namespace pgt::render {
namespace {

class OsMesaContext final : public GlContext {
 public:
  explicit OsMesaContext(const GlContextOptions& options) : options_(options) {
    const int attributes[] = {OSMESA_FORMAT,        OSMESA_RGBA,
                              OSMESA_DEPTH_BITS,    0,  // the renderer brings its own float depth
                              OSMESA_STENCIL_BITS,  0,
                              OSMESA_ACCUM_BITS,    0,
                              OSMESA_PROFILE,       OSMESA_CORE_PROFILE,
                              OSMESA_CONTEXT_MAJOR_VERSION, options.major_version,
                              OSMESA_CONTEXT_MINOR_VERSION, options.minor_version,
                              0};
    context_ = OSMesaCreateContextAttribs(attributes, nullptr);
    if (context_ == nullptr) {
      throw RenderError("OSMesa could not create an OpenGL " + version() +
                        " core-profile context (OSMesaCreateContextAttribs returned null; "
                        "is Mesa's OSMesa/llvmpipe installed and does it support that version?)");
    }
    make_current();
  }

  ~OsMesaContext() override { OSMesaDestroyContext(context_); }
  OsMesaContext(const OsMesaContext&) = delete;
  OsMesaContext& operator=(const OsMesaContext&) = delete;

  void make_current() override {
    // OSMesa needs a client colour buffer to bind; drawing goes to FBOs, so it stays tiny.
    if (OSMesaMakeCurrent(context_, buffer_.data(), GL_UNSIGNED_BYTE, kBufferSize, kBufferSize) == GL_FALSE)
      throw RenderError("OSMesaMakeCurrent failed for the OpenGL " + version() + " context");
  }

  Proc proc_address(const char* name) const override {
    return reinterpret_cast<Proc>(OSMesaGetProcAddress(name));
  }

  std::string description() const override { return "OSMesa, OpenGL " + version() + " core"; }

 private:
  static constexpr int kBufferSize = 4;  // pixels per side of the unused default framebuffer
  std::string version() const {
    return std::to_string(options_.major_version) + "." + std::to_string(options_.minor_version);
  }

  GlContextOptions options_;
  OSMesaContext context_ = nullptr;
  std::vector<unsigned char> buffer_ = std::vector<unsigned char>(4 * kBufferSize * kBufferSize);
};

}  // namespace

std::unique_ptr<GlContext> create_osmesa_context(const GlContextOptions& options) {
  return std::make_unique<OsMesaContext>(options);
}

std::unique_ptr<GlContext> create_default_gl_context(const GlContextOptions& options) {
  return create_osmesa_context(options);
}

}  // namespace pgt::render
