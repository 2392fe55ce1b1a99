// How the GL backend gets a context: OSMesa (gl_osmesa/) or EGL (gl_egl/). One GL backend
// (gl_driver.cpp) runs the probes on either; a provider only makes the context current and
// finds the functions.
#pragma once

#include <memory>
#include <string>

#include "envmap/driver.hpp"

namespace envmap {

class GlContext {
 public:
  virtual ~GlContext() = default;
  virtual void makeCurrent() = 0;                  // throws DriverError
  virtual void* proc(const char* name) const = 0;  // a GL function of this context
  virtual std::string platform() const = 0;        // "OSMesa", "EGL device", ...
  virtual bool es() const { return false; }        // an OpenGL ES 3.2 context
  // A compatibility-profile context on the same device, for the fixed-function methods
  // (texgen-*); DriverError with the reason where there is none.
  virtual std::unique_ptr<GlContext> compatibility() {
    throw DriverError(platform() + " makes no compatibility-profile context");
  }
};

// The GL backend on `context` (OpenGL 4.5 core, or OpenGL ES 3.2 where context->es()), named
// `name` ("gl-osmesa", "gl-egl/llvmpipe", "gles-egl/llvmpipe").
std::unique_ptr<Driver> createGlDriver(std::unique_ptr<GlContext> context, std::string name);

}  // namespace envmap
