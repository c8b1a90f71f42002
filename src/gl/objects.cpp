#include "gl/objects.hpp"

#include <array>
#include <atomic>

namespace skin {
namespace {

std::array<std::atomic<int>, static_cast<int>(GlObjectKind::kCount)> g_live{};

template <typename Gen>
GLuint generate(Gen gen, const char* what) {
  GLuint name = 0;
  gen(1, &name);
  if (name == 0) checkGl(what);
  if (name == 0) throw GlError(std::string(what) + ": returned no name");
  return name;
}

}  // namespace

int liveGlObjects(GlObjectKind kind) {
  return g_live[static_cast<int>(kind)].load();
}
int liveGlObjects() {
  int total = 0;
  for (const auto& count : g_live) total += count.load();
  return total;
}
void noteGlObjectCreated(GlObjectKind kind) {
  ++g_live[static_cast<int>(kind)];
}
void noteGlObjectDeleted(GlObjectKind kind) {
  --g_live[static_cast<int>(kind)];
}

template <GlObjectKind Kind>
void GlName<Kind>::reset() {
  if (name_ == 0) return;
  switch (Kind) {
    case GlObjectKind::kTexture:
      glDeleteTextures(1, &name_);
      break;
    case GlObjectKind::kFramebuffer:
      glDeleteFramebuffers(1, &name_);
      break;
    case GlObjectKind::kRenderbuffer:
      glDeleteRenderbuffers(1, &name_);
      break;
    case GlObjectKind::kBuffer:
      glDeleteBuffers(1, &name_);
      break;
    case GlObjectKind::kVertexArray:
      glDeleteVertexArrays(1, &name_);
      break;
    case GlObjectKind::kQuery:
      glDeleteQueries(1, &name_);
      break;
    case GlObjectKind::kProgram:
      glDeleteProgram(name_);
      break;
    case GlObjectKind::kShader:
      glDeleteShader(name_);
      break;
    case GlObjectKind::kCount:
      break;
  }
  noteGlObjectDeleted(Kind);
  name_ = 0;
}

template class GlName<GlObjectKind::kTexture>;
template class GlName<GlObjectKind::kFramebuffer>;
template class GlName<GlObjectKind::kRenderbuffer>;
template class GlName<GlObjectKind::kBuffer>;
template class GlName<GlObjectKind::kVertexArray>;
template class GlName<GlObjectKind::kQuery>;
template class GlName<GlObjectKind::kProgram>;
template class GlName<GlObjectKind::kShader>;

TextureName genTexture() {
  return TextureName(generate(glGenTextures, "glGenTextures"));
}
FramebufferName genFramebuffer() {
  return FramebufferName(generate(glGenFramebuffers, "glGenFramebuffers"));
}
RenderbufferName genRenderbuffer() {
  return RenderbufferName(generate(glGenRenderbuffers, "glGenRenderbuffers"));
}
BufferName genBuffer() {
  return BufferName(generate(glGenBuffers, "glGenBuffers"));
}
VertexArrayName genVertexArray() {
  return VertexArrayName(generate(glGenVertexArrays, "glGenVertexArrays"));
}
QueryName genQuery() {
  return QueryName(generate(glGenQueries, "glGenQueries"));
}

}  // namespace skin
