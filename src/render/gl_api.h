/* The OpenGL functions the renderer calls, loaded at run time.
 *
 * apogee does not link against libOSMesa or libEGL: they bring libLLVM
 * (55 MiB, 20 ms) into every start, --version and --help included. The
 * context (glctx_*.c) opens its library with dlopen when the first item is
 * drawn and fills this table through the library's GetProcAddress; the
 * renderer's calls go through it under their usual names.
 */
#ifndef AP_GL_API_H
#define AP_GL_API_H

#include <GL/glcorearb.h>

#include "render/gl_load.h"

#define AP_GL_FUNCTIONS \
    X(PFNGLACTIVETEXTUREPROC, glActiveTexture) \
    X(PFNGLATTACHSHADERPROC, glAttachShader) \
    X(PFNGLBINDBUFFERPROC, glBindBuffer) \
    X(PFNGLBINDFRAMEBUFFERPROC, glBindFramebuffer) \
    X(PFNGLBINDRENDERBUFFERPROC, glBindRenderbuffer) \
    X(PFNGLBINDTEXTUREPROC, glBindTexture) \
    X(PFNGLBINDVERTEXARRAYPROC, glBindVertexArray) \
    X(PFNGLBLENDEQUATIONPROC, glBlendEquation) \
    X(PFNGLBLENDFUNCPROC, glBlendFunc) \
    X(PFNGLBLITFRAMEBUFFERPROC, glBlitFramebuffer) \
    X(PFNGLBUFFERDATAPROC, glBufferData) \
    X(PFNGLCHECKFRAMEBUFFERSTATUSPROC, glCheckFramebufferStatus) \
    X(PFNGLCLEARPROC, glClear) \
    X(PFNGLCLEARCOLORPROC, glClearColor) \
    X(PFNGLCLEARSTENCILPROC, glClearStencil) \
    X(PFNGLCOLORMASKPROC, glColorMask) \
    X(PFNGLCOMPILESHADERPROC, glCompileShader) \
    X(PFNGLCREATEPROGRAMPROC, glCreateProgram) \
    X(PFNGLCREATESHADERPROC, glCreateShader) \
    X(PFNGLDELETEFRAMEBUFFERSPROC, glDeleteFramebuffers) \
    X(PFNGLDELETERENDERBUFFERSPROC, glDeleteRenderbuffers) \
    X(PFNGLDELETESHADERPROC, glDeleteShader) \
    X(PFNGLDELETETEXTURESPROC, glDeleteTextures) \
    X(PFNGLDISABLEPROC, glDisable) \
    X(PFNGLDRAWARRAYSPROC, glDrawArrays) \
    X(PFNGLENABLEPROC, glEnable) \
    X(PFNGLENABLEVERTEXATTRIBARRAYPROC, glEnableVertexAttribArray) \
    X(PFNGLFRAMEBUFFERRENDERBUFFERPROC, glFramebufferRenderbuffer) \
    X(PFNGLFRAMEBUFFERTEXTURE2DPROC, glFramebufferTexture2D) \
    X(PFNGLGENBUFFERSPROC, glGenBuffers) \
    X(PFNGLGENFRAMEBUFFERSPROC, glGenFramebuffers) \
    X(PFNGLGENRENDERBUFFERSPROC, glGenRenderbuffers) \
    X(PFNGLGENTEXTURESPROC, glGenTextures) \
    X(PFNGLGENVERTEXARRAYSPROC, glGenVertexArrays) \
    X(PFNGLGETERRORPROC, glGetError) \
    X(PFNGLGETPROGRAMINFOLOGPROC, glGetProgramInfoLog) \
    X(PFNGLGETPROGRAMIVPROC, glGetProgramiv) \
    X(PFNGLGETSHADERINFOLOGPROC, glGetShaderInfoLog) \
    X(PFNGLGETSHADERIVPROC, glGetShaderiv) \
    X(PFNGLGETSTRINGPROC, glGetString) \
    X(PFNGLGETUNIFORMLOCATIONPROC, glGetUniformLocation) \
    X(PFNGLLINKPROGRAMPROC, glLinkProgram) \
    X(PFNGLPIXELSTOREIPROC, glPixelStorei) \
    X(PFNGLREADPIXELSPROC, glReadPixels) \
    X(PFNGLRENDERBUFFERSTORAGEPROC, glRenderbufferStorage) \
    X(PFNGLSCISSORPROC, glScissor) \
    X(PFNGLSHADERSOURCEPROC, glShaderSource) \
    X(PFNGLSTENCILFUNCPROC, glStencilFunc) \
    X(PFNGLSTENCILOPPROC, glStencilOp) \
    X(PFNGLTEXPARAMETERIPROC, glTexParameteri) \
    X(PFNGLTEXSTORAGE2DPROC, glTexStorage2D) \
    X(PFNGLTEXSUBIMAGE2DPROC, glTexSubImage2D) \
    X(PFNGLUNIFORM1IPROC, glUniform1i) \
    X(PFNGLUNIFORM2FPROC, glUniform2f) \
    X(PFNGLUNIFORM4FPROC, glUniform4f) \
    X(PFNGLUSEPROGRAMPROC, glUseProgram) \
    X(PFNGLVERTEXATTRIBPOINTERPROC, glVertexAttribPointer) \
    X(PFNGLVIEWPORTPROC, glViewport)

struct ap_gl_api {
#define X(type, name) type name;
    AP_GL_FUNCTIONS
#undef X
};

extern struct ap_gl_api ap_gl;


#ifndef AP_GL_API_IMPL
#define glActiveTexture ap_gl.glActiveTexture
#define glAttachShader ap_gl.glAttachShader
#define glBindBuffer ap_gl.glBindBuffer
#define glBindFramebuffer ap_gl.glBindFramebuffer
#define glBindRenderbuffer ap_gl.glBindRenderbuffer
#define glBindTexture ap_gl.glBindTexture
#define glBindVertexArray ap_gl.glBindVertexArray
#define glBlendEquation ap_gl.glBlendEquation
#define glBlendFunc ap_gl.glBlendFunc
#define glBlitFramebuffer ap_gl.glBlitFramebuffer
#define glBufferData ap_gl.glBufferData
#define glCheckFramebufferStatus ap_gl.glCheckFramebufferStatus
#define glClear ap_gl.glClear
#define glClearColor ap_gl.glClearColor
#define glClearStencil ap_gl.glClearStencil
#define glColorMask ap_gl.glColorMask
#define glCompileShader ap_gl.glCompileShader
#define glCreateProgram ap_gl.glCreateProgram
#define glCreateShader ap_gl.glCreateShader
#define glDeleteFramebuffers ap_gl.glDeleteFramebuffers
#define glDeleteRenderbuffers ap_gl.glDeleteRenderbuffers
#define glDeleteShader ap_gl.glDeleteShader
#define glDeleteTextures ap_gl.glDeleteTextures
#define glDisable ap_gl.glDisable
#define glDrawArrays ap_gl.glDrawArrays
#define glEnable ap_gl.glEnable
#define glEnableVertexAttribArray ap_gl.glEnableVertexAttribArray
#define glFramebufferRenderbuffer ap_gl.glFramebufferRenderbuffer
#define glFramebufferTexture2D ap_gl.glFramebufferTexture2D
#define glGenBuffers ap_gl.glGenBuffers
#define glGenFramebuffers ap_gl.glGenFramebuffers
#define glGenRenderbuffers ap_gl.glGenRenderbuffers
#define glGenTextures ap_gl.glGenTextures
#define glGenVertexArrays ap_gl.glGenVertexArrays
#define glGetError ap_gl.glGetError
#define glGetProgramInfoLog ap_gl.glGetProgramInfoLog
#define glGetProgramiv ap_gl.glGetProgramiv
#define glGetShaderInfoLog ap_gl.glGetShaderInfoLog
#define glGetShaderiv ap_gl.glGetShaderiv
#define glGetString ap_gl.glGetString
#define glGetUniformLocation ap_gl.glGetUniformLocation
#define glLinkProgram ap_gl.glLinkProgram
#define glPixelStorei ap_gl.glPixelStorei
#define glReadPixels ap_gl.glReadPixels
#define glRenderbufferStorage ap_gl.glRenderbufferStorage
#define glScissor ap_gl.glScissor
#define glShaderSource ap_gl.glShaderSource
#define glStencilFunc ap_gl.glStencilFunc
#define glStencilOp ap_gl.glStencilOp
#define glTexParameteri ap_gl.glTexParameteri
#define glTexStorage2D ap_gl.glTexStorage2D
#define glTexSubImage2D ap_gl.glTexSubImage2D
#define glUniform1i ap_gl.glUniform1i
#define glUniform2f ap_gl.glUniform2f
#define glUniform4f ap_gl.glUniform4f
#define glUseProgram ap_gl.glUseProgram
#define glVertexAttribPointer ap_gl.glVertexAttribPointer
#define glViewport ap_gl.glViewport
#endif

#endif
