// The OpenGL functions the GL backend calls, as pointers loaded from the context's own
// library (OSMesa or EGL), so that both context providers can live in one process: the
// driver class inherits them, and its calls read as plain GL.
#pragma once

#include <GL/glcorearb.h>

#include <string>

namespace envmap {

#define ENVMAP_GL_FUNCTIONS(X)                                   \
  X(PFNGLACTIVETEXTUREPROC, glActiveTexture)                     \
  X(PFNGLATTACHSHADERPROC, glAttachShader)                       \
  X(PFNGLBINDBUFFERPROC, glBindBuffer)                           \
  X(PFNGLBINDBUFFERBASEPROC, glBindBufferBase)                   \
  X(PFNGLBINDFRAMEBUFFERPROC, glBindFramebuffer)                 \
  X(PFNGLBINDTEXTUREPROC, glBindTexture)                         \
  X(PFNGLBINDVERTEXARRAYPROC, glBindVertexArray)                 \
  X(PFNGLBUFFERDATAPROC, glBufferData)                           \
  X(PFNGLBUFFERSUBDATAPROC, glBufferSubData)                     \
  X(PFNGLCHECKFRAMEBUFFERSTATUSPROC, glCheckFramebufferStatus)   \
  X(PFNGLCLEARBUFFERFVPROC, glClearBufferfv)                     \
  X(PFNGLCOMPILESHADERPROC, glCompileShader)                     \
  X(PFNGLCOMPRESSEDTEXSUBIMAGE2DPROC, glCompressedTexSubImage2D) \
  X(PFNGLCOPYTEXSUBIMAGE2DPROC, glCopyTexSubImage2D)             \
  X(PFNGLCREATEPROGRAMPROC, glCreateProgram)                     \
  X(PFNGLCREATESHADERPROC, glCreateShader)                       \
  X(PFNGLDELETEBUFFERSPROC, glDeleteBuffers)                     \
  X(PFNGLDELETEFRAMEBUFFERSPROC, glDeleteFramebuffers)           \
  X(PFNGLDELETEPROGRAMPROC, glDeleteProgram)                     \
  X(PFNGLDELETESHADERPROC, glDeleteShader)                       \
  X(PFNGLDELETETEXTURESPROC, glDeleteTextures)                   \
  X(PFNGLDELETEVERTEXARRAYSPROC, glDeleteVertexArrays)           \
  X(PFNGLDISABLEPROC, glDisable)                                 \
  X(PFNGLDISPATCHCOMPUTEPROC, glDispatchCompute)                 \
  X(PFNGLDRAWARRAYSPROC, glDrawArrays)                           \
  X(PFNGLDRAWBUFFERSPROC, glDrawBuffers)                         \
  X(PFNGLENABLEPROC, glEnable)                                   \
  X(PFNGLFINISHPROC, glFinish)                                   \
  X(PFNGLFRAMEBUFFERTEXTUREPROC, glFramebufferTexture)           \
  X(PFNGLFRAMEBUFFERTEXTURE2DPROC, glFramebufferTexture2D)       \
  X(PFNGLGENBUFFERSPROC, glGenBuffers)                           \
  X(PFNGLGENFRAMEBUFFERSPROC, glGenFramebuffers)                 \
  X(PFNGLGENTEXTURESPROC, glGenTextures)                         \
  X(PFNGLGENVERTEXARRAYSPROC, glGenVertexArrays)                 \
  X(PFNGLGETBUFFERSUBDATAPROC, glGetBufferSubData)               \
  X(PFNGLGETERRORPROC, glGetError)                               \
  X(PFNGLGETINTEGERVPROC, glGetIntegerv)                         \
  X(PFNGLGETFLOATVPROC, glGetFloatv)                             \
  X(PFNGLGETPROGRAMINFOLOGPROC, glGetProgramInfoLog)             \
  X(PFNGLGETPROGRAMIVPROC, glGetProgramiv)                       \
  X(PFNGLGETSHADERINFOLOGPROC, glGetShaderInfoLog)               \
  X(PFNGLGETSHADERIVPROC, glGetShaderiv)                         \
  X(PFNGLGETSTRINGPROC, glGetString)                             \
  X(PFNGLLINKPROGRAMPROC, glLinkProgram)                         \
  X(PFNGLMAPBUFFERRANGEPROC, glMapBufferRange)                   \
  X(PFNGLMEMORYBARRIERPROC, glMemoryBarrier)                     \
  X(PFNGLPIXELSTOREIPROC, glPixelStorei)                         \
  X(PFNGLREADBUFFERPROC, glReadBuffer)                           \
  X(PFNGLREADPIXELSPROC, glReadPixels)                           \
  X(PFNGLSHADERSOURCEPROC, glShaderSource)                       \
  X(PFNGLTEXIMAGE2DPROC, glTexImage2D)                           \
  X(PFNGLTEXPARAMETERFPROC, glTexParameterf)                     \
  X(PFNGLTEXPARAMETERIPROC, glTexParameteri)                     \
  X(PFNGLTEXSTORAGE2DPROC, glTexStorage2D)                       \
  X(PFNGLTEXSTORAGE3DPROC, glTexStorage3D)                       \
  X(PFNGLTEXSUBIMAGE2DPROC, glTexSubImage2D)                     \
  X(PFNGLTEXSUBIMAGE3DPROC, glTexSubImage3D)                     \
  X(PFNGLTEXTURESUBIMAGE3DPROC, glTextureSubImage3D)             \
  X(PFNGLTEXTUREVIEWPROC, glTextureView)                         \
  X(PFNGLUNIFORM1IPROC, glUniform1i)                             \
  X(PFNGLUNMAPBUFFERPROC, glUnmapBuffer)                         \
  X(PFNGLUSEPROGRAMPROC, glUseProgram)                           \
  X(PFNGLVIEWPORTPROC, glViewport)

struct GlFunctions {
#define ENVMAP_GL_MEMBER(type, name) type name = nullptr;
  ENVMAP_GL_FUNCTIONS(ENVMAP_GL_MEMBER)
#undef ENVMAP_GL_MEMBER
  // Loads every function through `proc`; the name of the first one missing, or empty.
  template <typename Proc>
  std::string load(Proc proc) {
#define ENVMAP_GL_LOAD(type, name)            \
  name = reinterpret_cast<type>(proc(#name)); \
  if (!name) return #name;
    ENVMAP_GL_FUNCTIONS(ENVMAP_GL_LOAD)
#undef ENVMAP_GL_LOAD
    return "";
  }
};

}  // namespace envmap
