// The one interface every backend implements (model: amber::Engine).
//
// Lifecycle:
//   1. createDriver(name, options) starts the API (instance/device or context). A name that is
//      not compiled in, or a driver that cannot start here, gives no driver and the reason.
//   2. identity() says what is running, for results and goldens.
//   3. For each probe: unsupported(setup) is checked first (three outcomes: run, skip with the
//      reason, fail); run(setup, inputs, outputs) then runs it on any number of samples. The
//      backend compiles the probe's shaders and builds its cube map on first use and keeps
//      them; it splits large batches into chunks internally, so memory stays bounded.
//   4. freshState() between cases: the cube images and samplers made so far are released, so
//      the next run creates and uploads its own (compiled shaders and pipelines are kept). A
//      case's verdict then cannot depend on what ran before it.
//   5. Destroying the driver releases everything it created.
// A driver is used from one thread at a time. Errors from the API throw DriverError.
#pragma once

#include <array>
#include <chrono>
#include <memory>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <glm/mat4x4.hpp>
#include <glm/vec4.hpp>

#include "envmap/probe.hpp"

namespace envmap {

struct DriverError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct DriverIdentity {
  std::string name;             // the driver's full name: "gl-osmesa", "vulkan/lavapipe"
  std::string api;              // "OpenGL 4.5 core", "Vulkan 1.3.230"
  std::string device;           // renderer / device name
  std::string driverVersion;    // the driver's own version string
  int subTexelPrecisionBits;    // Vulkan's limit; 0 where the API does not report one
  int mipmapPrecisionBits = 0;  // Vulkan's limit; 0 where the API does not report one
};

// The phases' clock, and the seconds since t on it (DriverTimings, a scene's judging time).
using Clock = std::chrono::steady_clock;
inline double since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

// Seconds spent per phase of run(), summed over its chunks, and the set-up before them.
struct DriverTimings {
  double upload = 0.0;    // inputs to the device
  double execute = 0.0;   // draw or dispatch, to completion
  double readback = 0.0;  // results back to host memory
  double setup = 0.0;     // prepare(): shaders compiled on first use, a fresh case's images
  // The data path: what throughput is measured by (set-up apart).
  double total() const { return upload + execute + readback; }
  void add(const DriverTimings& o) {
    upload += o.upload, execute += o.execute, readback += o.readback, setup += o.setup;
  }
};

// One frame of the seed's scene (suites/harness/scene.hpp): triangles drawn with the seed's
// shaders (drivers/shaders/scene.vert.glsl and scene.frag.glsl) into a width x height frame,
// no depth test and no culling (the scene sends only the triangles that face the eye, of a
// convex object, so none overlap).
struct SceneDraw {
  // The cube map and its filter, at the fragment stage: kind Lookup (texel ids, NEAREST, in
  // lookup.format), Linear (texel ids, LINEAR, seamless) or Faces (the seed's 1x1 colours).
  ProbeSetup lookup;
  bool perVertex = true;  // R or T per vertex and interpolated, as the seed does; else per pixel
  bool refract = false;   // refract(I, N, eta), else reflect(I, N)
  float eta = 1.0f;
  int width = 0, height = 0;  // each 1 .. kTargetWidth
  glm::mat4 modelView{1.0f}, projection{1.0f};
  std::span<const glm::vec4> vertices;  // per vertex: position (w = 1), normal (w = 0)
};
// The storage buffer the scene's vertex shader reads: ModelView's four columns, Projection's,
// (eta, 0, 0, 0), then the vertices.
constexpr size_t kSceneHeaderVec4s = 9;

// What a driver offers, found once at start-up; every backend's support policy is the same
// function of it (Driver::unsupported). A capability the driver lacks holds the reason, in the
// API's words; nothing when it is offered.
struct Capabilities {
  int maxCubeSize = 0;    // a cube face's largest size
  int max2dSize = 0;      // a 2D image's largest side (the other parameterizations' maps)
  std::string max2dName;  // the limit's name: "GL_MAX_TEXTURE_SIZE", "maxImageDimension2D"
  std::optional<std::string> noFloat16;      // explicit 16-bit float arithmetic (float16 methods)
  std::optional<std::string> noMediump;      // relaxed precision that is really relaxed
  std::optional<std::string> noLinearFloat;  // LINEAR filtering of RGBA32F
  std::optional<std::string> noNonSeamless;  // non-seamless cube-map filtering
  std::optional<std::string> noSamplerLodBias;  // a sampler's (texture's) own LOD bias
  std::optional<std::string> noQueryLod;        // textureQueryLod
  std::optional<std::string> noTexgen;  // fixed-function texture coordinate generation (texgen-*)
  // Per texel format: why the device cannot sample a cube of it, or filter one LINEAR (the
  // depth formats, which a device reports one by one).
  std::array<std::optional<std::string>, kTexelFormatCount> noFormat, noLinearFormat;
  std::optional<std::string> noCubeArray;  // cube map arrays (Vulkan's imageCubeArray)
  int maxArrayLayers = 0;                  // a cube map array's layer-faces at most (6 per cube)
  std::string maxArrayLayersName;          // "GL_MAX_ARRAY_TEXTURE_LAYERS", "maxImageArrayLayers"
  // Per upload path (probe.hpp's Upload): why the API cannot upload a cube that way.
  std::array<std::optional<std::string>, kUploadCount> noUpload;
  // Per render path (probe.hpp's RenderPath): why the backend cannot draw a cube that way.
  std::array<std::optional<std::string>, kRenderPathCount> noRender;
  float maxLodBias = 2.0f;  // GL_MAX_TEXTURE_LOD_BIAS, maxSamplerLodBias (both at least 2)
  std::string maxLodBiasName;
};

class Driver {
 public:
  virtual ~Driver() = default;
  const DriverIdentity& identity() const { return id_; }
  // Answers to `name` from now on: a variant's (driverVariants()), started from its base; a
  // variant that overrides the API version the driver reports says so after it (`apiNote`).
  void answerAs(std::string name, const std::string& apiNote = "") {
    id_.name = std::move(name);
    if (!apiNote.empty()) id_.api += " (" + apiNote + ")";
  }
  // Why this driver cannot run `setup`, or nothing when it can: the capabilities, read by one
  // policy for every backend.
  std::optional<std::string> unsupported(const ProbeSetup& setup) const;
  const Capabilities& capabilities() const { return caps_; }
  // inputs.size() == samples * inputVec4s(kind), outputs.size() == samples * outputVec4s(kind).
  // Each output is what the driver returned, as raw float32 bits. Prepares the probe, then
  // runs it in chunks of at most kChunkSamples.
  DriverTimings run(const ProbeSetup& setup, std::span<const glm::vec4> inputs,
                    std::span<glm::vec4> outputs);
  // Releases the images and samplers of earlier runs; the next run makes its own.
  void freshState() { releaseCaseState(); }

  // Why this driver cannot draw `draw`, or nothing when it can.
  std::optional<std::string> unsupportedScene(const SceneDraw& draw) const;
  // Draws one frame. pixels.size() == width * height * 2, row after row from window y = 0
  // (NDC y = -1 on both APIs): per pixel [0] the vector the fragment looked up with (w = 1),
  // [1] the texel sampled; both (0, 0, 0, 0) where no fragment was written. execute is the
  // draw, to completion.
  DriverTimings renderScene(const SceneDraw& draw, std::span<glm::vec4> pixels);

 protected:
  DriverIdentity id_;  // filled by the backend as it starts
  Capabilities caps_;  // filled by the backend as it starts
  // Makes setup's shaders and cube map current, building them on first use, with room for
  // chunks of `chunkSamples` (<= kChunkSamples; buffers grow on demand, so small runs stay small).
  virtual void prepare(const ProbeSetup& setup, uint32_t chunkSamples) = 0;
  // Runs n <= kChunkSamples samples of the prepared probe, adding its phases' times to t.
  virtual void runChunk(const ProbeSetup& setup, uint32_t n, std::span<const glm::vec4> in,
                        std::span<glm::vec4> out, DriverTimings& t) = 0;
  // Destroys every cube image and sampler made so far.
  virtual void releaseCaseState() = 0;
  // The backend's own reasons it cannot draw a scene.
  virtual std::optional<std::string> sceneUnsupported() const { return std::nullopt; }
  // Draws the scene after prepare(draw.lookup, ...): `buffer` is the vertex shader's storage
  // buffer (kSceneHeaderVec4s, then the vertices).
  virtual void drawScene(const SceneDraw& draw, std::span<const glm::vec4> buffer,
                         std::span<glm::vec4> pixels, DriverTimings& t) = 0;
};

// A driver started under settings its implementation reads as it loads (Mesa's GALLIVM_PERF,
// MESA_LOADER_DRIVER_OVERRIDE): offered where what it needs is offered, and started only in a
// process that has started no driver before (else the library has read its settings already).
struct DriverVariant {
  std::string name;                // "gl-egl/zink", "vulkan/lavapipe+brilinear"
  std::string start;               // the driver to start once `env` is set
  std::vector<std::string> needs;  // the offers it runs on
  std::vector<std::pair<std::string, std::string>> env;
  std::string what;                // one line for people
  std::vector<std::string> scope;  // the items it runs (globs over item names); empty: all
};
const std::vector<DriverVariant>& driverVariants();
const DriverVariant* variantOf(std::string_view name);

struct DriverOptions {
  // "vulkan": the first device whose suite name (e.g. "swiftshader") is this or whose device
  // name contains it (empty: the first device). Ignored for a full name like "vulkan/lavapipe".
  std::string device;
};

struct DriverStart {
  std::unique_ptr<Driver> driver;  // null when the driver is not available
  std::string reason;              // "not compiled in" or "not available here: <why>"
};
// `name` is a backend ("gl-osmesa"; "vulkan", a device chosen by options.device) or a full
// name ("vulkan/swiftshader").
DriverStart createDriver(std::string_view name, const DriverOptions& options = {});

// Every backend the factory knows, compiled in or not.
std::vector<std::string> driverNames();
// Whether `name` is a backend or backend/device name the factory may know.
bool knownDriverName(std::string_view name);

// The drivers this machine offers, by full name: gl-osmesa, and vulkan/<device> for every
// Vulkan device (vulkan_devices.hpp says where they are looked for). A backend that is not
// compiled in or reaches no device is listed by its backend name with the reason. Loads the
// Vulkan ICDs into this process: run it where that does not matter (a worker).
struct DriverOffer {
  std::string name;    // "gl-osmesa", "vulkan/lavapipe"; the backend's name when unavailable
  std::string device;  // the device's own name, where known before starting it
  std::string reason;  // empty when the driver may start
  std::string icd;     // Vulkan: the manifest its ICD loads from (empty: the loader's own search)
};
std::vector<DriverOffer> offeredDrivers();

// `requested` as a full name among `offers`: a full name as it is; "vulkan" the first Vulkan
// offer whose suite name is options.device or whose device name contains it. Nothing when
// none fits; `reason` then says why, and what was offered.
std::optional<std::string> resolveDriver(std::string_view requested, const DriverOptions& options,
                                         const std::vector<DriverOffer>& offers,
                                         std::string& reason);

// A driver's name as part of a file name: "vulkan/lavapipe" -> "vulkan-lavapipe".
std::string driverFileStem(std::string_view name);

// Why no driver can run setup's method, or nothing: a method of another probe, or textureLod
// chosen where it is the only form (compute has no implicit derivatives). Backends add their
// own reasons.
std::optional<std::string> unsupportedMethod(const ProbeSetup& setup);

// Samples per draw or dispatch, at most: a 1024 x 1024 render target, 16 MiB per RGBA32F
// attachment.
constexpr uint32_t kChunkSamples = 1u << 20;
constexpr uint32_t kTargetWidth = 1024;
// Render target rows for chunks of `samples`: enough, rounded up to a power of two so that
// growing buffers are rebuilt rarely.
uint32_t targetRows(uint32_t samples);

// The source of a probe's stage, shared by GL, GLES and Vulkan: the #version line, the
// probe's defines, drivers/shaders/probe.glsl and the stage's main. `vertex` gives the
// full-screen triangle that the fragment stage draws with. GLSL 4.50, or with `es` GLSL ES
// 3.20 with highp defaults for floats, ints and samplers (GLSL ES 3.20 §4.7.4: fragment
// shaders have no default float precision, samplers default to lowp), so that only the
// mediump method runs at medium precision.
std::string probeShaderSource(const ProbeSetup& setup, bool vertex = false, bool es = false);
// The render probe's shaders for drawing its cube by `path` (probe.hpp's RenderPath): the
// vertex stage (with `layered`: the geometry stage's vertices, or with `multiview` the cameras
// chosen by gl_ViewIndex), the geometry stage of GL's layered draw, and the fragment stage.
enum class RenderStage { Vertex, Geometry, Fragment };
std::string renderShaderSource(RenderStage stage, bool layered, bool multiview, bool es = false);
// The scene's vertex or fragment shader for `draw`, with the same #version lines.
std::string sceneShaderSource(const SceneDraw& draw, bool vertex, bool es = false);

}  // namespace envmap
