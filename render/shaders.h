#pragma once

// GLSL 4.50 sources of the renderer's two programs (internal to render/).
namespace pgt::render::shaders {

// Scene surfaces: transforms scene coordinates (metres) to clip space.
extern const char* const kSceneVertex;
// Band-limited procedural grey texture (value-noise octaves in surface metres, faded by the
// pixel footprint) and the actor id.
extern const char* const kSceneFragment;
// Sky: a full-screen triangle at the far end of the reversed depth range, drawn only where
// nothing else was; grey from the world direction of the pixel.
extern const char* const kSkyVertex;
extern const char* const kSkyFragment;

}  // namespace pgt::render::shaders
