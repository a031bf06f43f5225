#pragma once

#include <stdexcept>
#include <string>

namespace pgt::render {

// Thrown when rendering cannot happen at all: no GL context, missing GL entry points,
// a shader that does not compile, an incomplete framebuffer, or a GL error during a frame.
// The message says which step failed and why.
class RenderError : public std::runtime_error {
 public:
  explicit RenderError(const std::string& what) : std::runtime_error(what) {}
};

}  // namespace pgt::render
