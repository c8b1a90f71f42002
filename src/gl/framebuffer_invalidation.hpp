// Telling the driver that attachments' contents are no longer needed (glInvalidateFramebuffer,
// GLES 3.0 core, desktop GL 4.3). On a tiler (Mali, V3D, PowerVR, Adreno) this is what keeps a
// depth buffer or a finished intermediate from being written out of tile memory to DRAM at the
// end of a pass, or read back in at the start of the next; on llvmpipe it saves nothing.
#pragma once

#include <cstddef>
#include <initializer_list>

#include "gl/gl.hpp"

namespace skin {

// Whether the current context has glInvalidateFramebuffer: the entry point was loaded, and a
// desktop context is GL >= 4.3 (a loader may hand out a stub for an older one).
bool framebufferInvalidationSupported();

// Invalidates `attachments` of `framebuffer` (GL_COLOR_ATTACHMENTi, GL_DEPTH_ATTACHMENT, ...;
// GL_COLOR / GL_DEPTH / GL_STENCIL for framebuffer 0). It binds `framebuffer` to
// GL_DRAW_FRAMEBUFFER for the call and binds the caller's draw framebuffer back afterwards; the
// read binding is not touched. Returns `bytes` (what the caller counts as saved, e.g. for the
// stats) when the call was made, 0 when the context lacks it. A wrong attachment enum is left
// in the GL error flag for the caller's checkGl, as any other GL misuse.
std::size_t invalidateFramebuffer(GLuint framebuffer, std::initializer_list<GLenum> attachments,
                                  std::size_t bytes);

}  // namespace skin
