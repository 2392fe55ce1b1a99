// Probes: what one sample asks a driver, and how its inputs, outputs and cube map are laid out.
// Shared by every backend (they differ only in how they run the same GLSL) and by the harness
// that judges the readback.
#pragma once

#include <algorithm>
#include <array>
#include <compare>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <glm/mat4x4.hpp>
#include <glm/vec4.hpp>

#include "envmap/block.hpp"
#include "envmap/compare.hpp"
#include "envmap/cube.hpp"
#include "envmap/parameterization.hpp"
#include "envmap/texel_format.hpp"
#include "envmap/wrap.hpp"

namespace envmap {

enum class ProbeKind : uint8_t {
  Lookup,         // NEAREST sample of a cube map whose texels encode (face, i, j)
  Faces,          // the seed's 1x1 cube map in six colours, 8-bit RGB
  Reflect,        // reflect(I, N) as computed
  Refract,        // refract(I, N, eta) as computed
  EnvmapReflect,  // the seed's shaders end to end: R = reflect(I, N), then texture(cube, R)
  EnvmapRefract,  // T = refract(I, N, eta), then texture(cube, T)
  Linear,         // LINEAR sample of the texel-id cube: the readback is the blend itself
  LinearCorners,  // LINEAR sample of a 2 x 2 cube whose three texels at each corner are equal
  Mip,            // a mipmapped texel-id cube, the level chosen by the method: the readback names
                  // the level (or the blend of two) and the texel in it
  Gather,         // textureGather of a cube whose every component holds a packed texel id: the
                  // readback names the four texels of the 2 x 2 footprint, in the spec's order
  Compare,        // samplerCubeShadow, NEAREST, of a depth cube whose every texel holds its own
                  // depth: the readback is the comparison with the sample's reference, 0 or 1
  CompareLinear,  // the same, LINEAR: the comparisons of the 2 x 2 footprint filtered
  Render,         // NEAREST sample of a cube the driver drew through six 90-degree cameras
                  // (renderCameras), each texel the direction through its pixel's centre
};
constexpr int kProbeKindCount = 13;

// What a kind takes besides RGBA32F texel ids on a plain cube with CLAMP_TO_EDGE
// (ProbeKindRow::takes, a bit each), as the support policy reads it (Driver::unsupported).
enum KindTakes : uint8_t {
  kTakesFormats = 1,  // texel formats other than RGBA32F (its cube's ids packed into them)
  kTakesPicture = 2,  // a picture's colours as its cube (ProbeSetup::content)
  kTakesScene = 4,    // being the scene's cube (SceneDraw::lookup)
  kTakesWrap = 8,     // a wrap mode other than CLAMP_TO_EDGE on its sampler
  kTakesArray = 16,   // a cube map array (ProbeSetup::cubeLayers)
};

// What a probe kind is, one row each (probe.cpp's table, in ProbeKind's order): its name, the
// vec4s a sample reads and writes (below), the numbers of one input line of text, its cube, how
// it samples, and the CSV columns `probe` prints and `judge` reads (cli/readbacks.hpp).
struct ProbeKindRow {
  std::string_view name;
  int inputVec4s, outputVec4s, inputColumns;
  int cubeSize;  // its faces' size whatever the case asks (faces 1, linear-corners 2), or 0
  bool samplesCube, filtersLinear, mipmapped, compares;
  bool rawReadback;  // the readback written as r,g,b,a (a blend, a level's id, a comparison)
  bool layerColumn;  // on a cube map array, the layer coordinate is an input column after x,y,z
  std::string_view inputHeader;     // the input columns
  std::string_view vectorHeader;    // the vector it returns ("" for none)
  std::string_view readbackHeader;  // its own readback columns (gather's taps); "": r,g,b,a where
                                    // raw, face,i,j where it samples the cube, else none
  uint8_t takes;                    // KindTakes' bits
  // Its define in probe.glsl: its own, or the kind whose sample it is (linear's and render's the
  // lookup's, compare-linear's the compare's: the sampler filters, or the cube was drawn).
  std::string_view shaderDefine;
};
const ProbeKindRow& probeKindRow(ProbeKind k);
bool kindTakes(ProbeKind k, KindTakes what);

// The ways a shader author writes an operation (each a shader variant of its probe):
//   reflect: builtin reflect(); explicit I - 2.0*dot(N,I)*N; seed 2(N.V)N - V with V = -I; and
//            both formulas `precise`.
//   refract: builtin refract(); explicit, the GLSL formula written out; heckbert, the vector
//            form with c1 = -dot(N,I), c2 = sqrt(1 - eta^2 (1 - c1^2)): eta I + (eta c1 - c2) N;
//            mediump, builtin refract() at relaxed precision (reflect() too); float16,
//            builtin reflect() or refract() on f16vec3 (GL_EXT_shader_explicit_arithmetic_
//            types_float16, Vulkan's shaderFloat16), judged by the binary16 tier as mediump.
//   lookup:  builtin, the hardware samplerCube; lod, textureLod(..., 0) in the fragment stage;
//            manual-face, face selection in the shader and a 2D array sample (as engines that
//            emulate cube maps do); sphere-map, equirect, dual-paraboloid, octahedral: another
//            parameterization of the environment at matched memory (parameterization.hpp),
//            its formula in the shader and a 2D array sample of its own image;
//            texgen-normal-map, texgen-reflection-map, texgen-sphere-map: no shader at all, the
//            compatibility profile's texture coordinate generation (GL 4.6 compatibility
//            §12.1.3, Generating Texture Coordinates) on points, NORMAL_MAP (s, t, r) = n_e, the
//            eye-space normal, REFLECTION_MAP r = u - 2 n_e (n_e . u), u the unit vector from
//            the origin to the vertex in eye coordinates, then the fixed-function cube map
//            sample; SPHERE_MAP s = r_x / m + 1/2, t = r_y / m + 1/2, m = 2 sqrt(r_x^2 + r_y^2 +
//            (r_z + 1)^2), then a 2D sample of the sphere map's image (sphere-map's).
//   gather:  builtin, textureGather(cube, P) and textureGather(cube, P, 1) (components 0 and 1);
//            blue-alpha, components 2 and 3.
//   compare: builtin, texture(cubeShadow, vec4(P, D_ref)); gather, textureGather(cubeShadow, P,
//            D_ref): the comparisons of the 2 x 2 footprint's four taps.
//   mip:     builtin, texture() with the derivatives of each 2 x 2 quad of fragments (the
//            inputs lay each quad out on a plane: mip_cases.cpp); bias, texture(cube, P, bias)
//            of such quads; query-lod, textureQueryLod(cube, P) of such quads, its (x, y) the
//            readback's; lod, textureLod(cube, P, lambda); grad, textureGrad(cube, P, dPdx,
//            dPdy), both stages. Implicit derivatives exist in fragments only.
// Each formulation of reflect and refract is the same formula up to exact negations, so each is
// judged by its probe's oracle; mediump by the relaxed tier (ball.hpp). Each parameterization
// has its own oracle.
enum class Method : uint8_t {
  Builtin,
  Explicit,
  Seed,
  ExplicitPrecise,
  SeedPrecise,
  Heckbert,
  Mediump,
  Lod,
  ManualFace,
  Float16,
  SphereMap,
  Equirect,
  DualParaboloid,
  Octahedral,
  Grad,
  Bias,
  QueryLod,
  BlueAlpha,
  Gather,
  TexgenNormalMap,
  TexgenReflectionMap,
  TexgenSphereMap,
};
constexpr int kMethodCount = 22;
// The fixed-function methods (texgen-*): drawn on a compatibility context, no shader.
bool fixedFunction(Method m);
std::string_view methodName(Method m);
std::optional<Method> methodFromName(std::string_view name);
// Whether `m` is a way of writing probe `k` (builtin is every probe's).
bool methodApplies(ProbeKind k, Method m);
// Whether `m` takes its derivatives from the 2 x 2 quad of fragments (texture() with or without
// bias, textureQueryLod): fragment shaders only.
bool implicitDerivatives(ProbeKind k, Method m);
// Whether `m`'s shader declares its result `precise` (explicit-precise, seed-precise): GLSL
// 4.60 §4.8.2 then asks for the operations "in their stated order and with operator
// consistency", so the same inputs must give the same bits wherever they sit in a batch.
bool declaresPrecise(Method m);
// The parameterization a lookup method samples, or nothing for the cube map.
std::optional<Parameterization> parameterizationOf(Method m);

enum class Stage : uint8_t {
  Fragment,  // one fragment per sample, texture() as the seed's fragment shader does
  Compute,   // one invocation per sample, textureLod(..., 0)
};

std::string_view probeName(ProbeKind k);  // "lookup", "faces", "reflect", ... "envmap-refract"
std::optional<ProbeKind> probeFromName(std::string_view name);
std::string_view stageName(Stage s);  // "fragment", "compute"
std::optional<Stage> stageFromName(std::string_view name);
std::vector<std::string> probeNames();  // every probe's name, in ProbeKind order
std::vector<std::string> stageNames();
std::vector<std::string> methodNames();     // every method's name, in Method order
std::vector<std::string> formatNames();     // every texel format's name, in TexelFormat order
std::vector<std::string> compareOpNames();  // every compare function's name, in CompareOp order
std::vector<std::string> wrapNames();       // every wrap mode's name, in Wrap order

// Per sample, the shader reads inputVec4s() vec4s (std430):
//   lookup, faces,
//   linear*, gather:    [0] = direction (xyz); on a cube map array (ProbeSetup::cubeLayers),
//                       the layer coordinate (w)
//   compare*:           [0] = direction (xyz), the reference D_ref (w); on a cube map array the
//                       layer coordinate is the case's (ProbeSetup::arrayLayer)
//   mip:                [0] = P (xyz), lambda (w, lod) or bias (w, bias); [1] = dPdx; [2] =
//                       dPdy (xyz, grad)
//   reflect, refract,
//   envmap-*:           [0] = I (xyz), eta (w, refract only); [1] = N (xyz)
// and writes outputVec4s() vec4s:
//   lookup, faces,
//   linear*:            [0] = the texel (or blend) as sampled
//   mip:                [0] = the texel (face, i, j, level), or the blend of two levels';
//                       query-lod: (x, y, 0, 0) as textureQueryLod returns them
//   compare*:           [0] = (the comparison's result, 0, 0, 0); gather: the four taps'
//                       comparisons in textureGather's order
//   gather:             [0], [1] = textureGather of the method's two components, each the four
//                       taps (i0, j1), (i1, j1), (i1, j0), (i0, j0) as packed ids
//   reflect, refract:   [0] = the vector (xyz)
//   envmap-*:           [0] = the vector (xyz); [1] = the texel sampled with it
int inputVec4s(ProbeKind k);
constexpr int kMaxInputVec4s = 3;  // the most any probe reads per sample (mip)
int outputVec4s(ProbeKind k);
bool samplesCube(ProbeKind k);    // every probe but reflect and refract
bool filtersLinear(ProbeKind k);  // linear, linear-corners

bool mipmapped(ProbeKind k);  // mip
bool compares(ProbeKind k);   // compare, compare-linear
// The face size the probe's cube map uses: faces is always 1x1, linear-corners 2x2, the others
// `requested`.
int cubeSize(ProbeKind k, int requested);
// The number of inputs the probe takes on one line of text: 3 for a direction, 6 for I and N,
// 7 with eta, 10 for mip (P, lambda, dPdx, dPdy), 4 for compare (P, D_ref).
int inputColumns(ProbeKind k);

// The format a probe takes where none is asked for: d32f for the compare probes, else rgba32f.
TexelFormat defaultFormat(ProbeKind k);

// The mip chain of the mip probe's cube and how its sampler picks levels: GL 4.6 §8.14.3 and
// Vulkan's "Image Level(s) Selection". Levels are made 0 .. levels - 1 (each half the one
// before, down to 1 x 1 at most); the sampler sees base .. min(max, levels - 1) (GL's
// TEXTURE_BASE_LEVEL and TEXTURE_MAX_LEVEL; Vulkan's view baseMipLevel and levelCount); lambda
// is clamped to [minLod, maxLod] (GL's TEXTURE_MIN_LOD and TEXTURE_MAX_LOD; Vulkan's sampler
// minLod and maxLod) after the bias is added (GL's TEXTURE_LOD_BIAS, Vulkan's mipLodBias, plus
// the shader's). Within a level NEAREST or LINEAR; between levels NEAREST or LINEAR.
struct MipChain {
  int levels = 1;
  int base = 0, max = 1000;
  float minLod = -1000.0f, maxLod = 1000.0f;
  bool linear = false;    // NEAREST_MIPMAP_LINEAR (VK_SAMPLER_MIPMAP_MODE_LINEAR), else _NEAREST
  float bias = 0.0f;      // the sampler's LOD bias
  bool bilinear = false;  // LINEAR within each level (LINEAR_MIPMAP_*; Vulkan's min and mag
                          // filter LINEAR), seamless as ProbeSetup says; else NEAREST
  auto operator<=>(const MipChain&) const = default;
  int top() const { return std::min(max, levels - 1); }  // the last level the sampler sees
};
// The levels of a full chain for face size n: log2(n) + 1.
int fullChain(int faceSize);

// The cube sampler's wrap mode (GL TEXTURE_WRAP_S/T/R, Vulkan addressModeU/V/W; the enum is the
// oracle's, wrap.hpp). Cube maps ignore it where seamless: Vulkan's "Wrapping Operation" ("cube
// images ignore the wrap modes specified in the sampler"), GL 4.6 §8.13.1 with
// TEXTURE_CUBE_MAP_SEAMLESS, OpenGL ES always; so the oracles judge every mode as CLAMP_TO_EDGE
// there. Without seamless filtering (desktop GL, Vulkan with VK_EXT_non_seamless_cube_map) the
// modes apply within the face (faceWrap).
std::string_view wrapName(Wrap w);  // "clamp-to-edge", "repeat", "mirrored-repeat", ...
std::optional<Wrap> wrapFromName(std::string_view name);

// How a plain cube's texels get in (#28: "an upload path alone can break a driver"); every case
// but the upload/ cases takes the first:
//   storage       GL: immutable storage (TexStorage2D), then TexSubImage2D a face and level;
//                 Vulkan: one buffer-to-image copy region a level, its six faces in it
//   per-face      GL: TexImage2D a face and level, the seed's mutable texture;
//                 Vulkan: one copy region a face and level
//   pixel-buffer  GL: immutable storage, then TexSubImage2D a face and level from a pixel
//                 unpack buffer (GL 4.6 §8.4.4.1: the data pointer an offset into the buffer)
//   all-faces     GL: TextureSubImage3D over the six faces of a level at once (GL 4.6 §8.6:
//                 a cube map's faces are its layers in Table 8.19's order; direct state access)
enum class Upload : uint8_t { Storage, PerFace, PixelBuffer, AllFaces };
constexpr int kUploadCount = 4;
std::string_view uploadName(Upload u);  // "storage", "per-face", "pixel-buffer", "all-faces"
std::optional<Upload> uploadFromName(std::string_view name);
std::vector<std::string> uploadNames();

// How the render probe draws its cube through the six cameras (#28: "use 6 cameras directions
// from scene center, each with a 90 degree angle of view"):
//   per-face  one draw a face: GL a framebuffer with the face attached (FramebufferTexture2D);
//             Vulkan a render pass a face, its framebuffer a view of that layer
//   layered   one draw for the six: GL the cube attached whole (FramebufferTexture) and a
//             geometry shader writing gl_Layer; Vulkan multiview, gl_ViewIndex the face
//   copy      each face drawn into a 2D image, then copied in: GL CopyTexSubImage2D from the
//             framebuffer, Vulkan vkCmdCopyImage
enum class RenderPath : uint8_t { PerFace, Layered, Copy };
constexpr int kRenderPathCount = 3;
std::string_view renderPathName(RenderPath p);  // "per-face", "layered", "copy"
std::optional<RenderPath> renderPathFromName(std::string_view name);
std::vector<std::string> renderPathNames();

// The six cameras at the cube's centre, in layer order: camera f maps a point (x, y) of the
// face's normalized device coordinates to the world direction it sees, camera_f * (x, y, 1, 1)
// over its w. Each is the inverse of a 90-degree perspective times a look-at down the face's
// axis, up -Y for the side faces, +Z for +Y and -Z for -Y: the camera table GL and Vulkan
// applications use, since on both APIs texel row 0 is normalized y = -1 (a GL framebuffer's
// first row is window y = 0, a Vulkan one's is the viewport's top, at y = -1). Written from
// look-at and perspective, apart from the face table the oracle reads back with.
std::array<glm::mat4, kFaceCount> cubeCameras();

// The compare probes' compare function (GL TEXTURE_COMPARE_FUNC, Vulkan compareOp).
std::string_view compareOpName(CompareOp op);  // "never", "less", ..., "always"
std::optional<CompareOp> compareOpFromName(std::string_view name);

// What to run: which probe, on which stage, with which cube face size, and for LINEAR
// filtering whether the cube is seamless (Vulkan's default; GL's only with
// GL_TEXTURE_CUBE_MAP_SEAMLESS). NEAREST never reads across an edge, so there it is moot.
struct ProbeSetup {
  ProbeKind kind = ProbeKind::Lookup;
  Stage stage = Stage::Fragment;
  int faceSize = 64;
  bool seamless = true;
  Method method = Method::Builtin;
  TexelFormat format = TexelFormat::Rgba32f;
  MipChain mip{};                 // mip only
  Wrap wrap = Wrap::ClampToEdge;  // the cube sampler's (lookup and linear, the cube itself)
  CompareOp compare = CompareOp::LessOrEqual;  // compare* only
  // > 0: a cube map array of this many cubes (samplerCubeArray; GL TEXTURE_CUBE_MAP_ARRAY,
  // Vulkan VK_IMAGE_VIEW_TYPE_CUBE_ARRAY), each sample's layer coordinate in its input's w;
  // lookup, linear and gather, RGBA32F, one level (cubeArrayTexels says what each layer holds).
  // The compare probes (samplerCubeArrayShadow), whose w is the reference, and the mip probe,
  // whose w is lambda or the bias, take the case's layer coordinate `arrayLayer` instead (one
  // layer, not a tie); the mip probe's array has the setup's chain.
  int cubeLayers = 0;
  float arrayLayer = 0.0f;
  Upload upload = Upload::Storage;          // a plain cube's (not arrays, compressed or 2D maps)
  RenderPath render = RenderPath::PerFace;  // render only
  // render only: the cameras drawn through; nothing for the suite's own (cubeCameras).
  std::optional<std::array<glm::mat4, kFaceCount>> cameras{};
  // lookup and linear only: a picture's texels (a user's map, RGBA32F, faceSize^2 a face, one
  // level) uploaded in place of the texel ids; what the lookup returns is then its colour, for
  // the scene's colour frame (scenes.hpp), never judged as a texel id.
  std::shared_ptr<const struct CubeImage> content{};
  bool operator==(const ProbeSetup&) const = default;
};
// Where a setup's texels come from, as part of a backend's cube key: 0 for the suite's own;
// else the cameras' bits hashed (FNV-1a), or the content's address; never 0.
uint64_t sourceKey(const ProbeSetup& setup);

// The probe shader's sampler type beyond its kind's: the float cube (or shadow cube), a cube map
// array (CUBE_ARRAY), or a cube of an unsigned or signed integer format (SAMPLER_UINT,
// SAMPLER_INT). Shaders differ by it, so their caches key on it.
enum class SamplerType : uint8_t { Cube, CubeArray, UintCube, IntCube };
SamplerType samplerType(const ProbeSetup& setup);

// Whether the sampler filters LINEAR within a level: the linear kinds, compare-linear, a mip
// chain's bilinear levels (GL's TEXTURE_CUBE_MAP_SEAMLESS and Vulkan's non-seamless flag then
// apply).
bool filtersLinear(const ProbeSetup& setup);
// Whether seamless filtering (or its absence) changes what the sampler reads: LINEAR within a
// level, gather's footprint and wrap modes other than CLAMP_TO_EDGE read across a face edge or
// are clamped by it (GL 4.6 §8.13.1; Vulkan's "Cube Map Edge Handling", "Wrapping Operation");
// a NEAREST lookup clamped to the edge never reads across one.
bool seamlessMatters(const ProbeSetup& setup);
// The wrap mode within the face: the setup's where the cube is not seamless, else CLAMP_TO_EDGE
// (wrap.hpp: a seamless cube ignores its sampler's wrap modes).
Wrap faceWrap(const ProbeSetup& setup);

// A cube map's six faces, layer order +X -X +Y -Y +Z -Z, row j = 0 first, column i.
struct CubeImage {
  enum class Format { Rgba32f, Rgb8 };
  Format format;
  int size;
  std::vector<float> rgba32f;  // 6 * size * size * 4, for Rgba32f; then the other levels'
  std::vector<uint8_t> rgb8;   // 6 * size * size * 3, for Rgb8
  int levels = 1;              // the mip probe's: the full chain, level after level
  bool colours = false;        // a picture's colours (ProbeSetup::content), not texel ids
  int levelSize(int l) const { return std::max(1, size >> l); }
  size_t levelOffset(int l) const;  // floats before level l in rgba32f
};

// Lookup, envmap-* and linear: RGBA32F texels (face, i, j, 1), so the readback names the texel
// chosen (or, filtered, reveals the sampler's coordinate and weights). Linear-corners: the
// corner ids of linear.hpp. Faces: the seed's colours red, green, blue, cyan, magenta, yellow
// for +X, -X, +Y, -Y, +Z, -Z. Mip: every level of the full chain, texels (face, i, j, level).
CubeImage cubeImageFor(ProbeKind k, int faceSize);
// cubeImageFor's host bytes, kept for the two (kind, size) asked for last, so that a fresh
// case's upload need not build them again (a 1024 x 1024 cube is 96 MiB). The device images
// made from them are each driver's own, fresh per case.
std::shared_ptr<const CubeImage> hostCubeImage(ProbeKind k, int faceSize);
// The texels a setup's cube is made of: its content, else hostCubeImage's; and their bytes in
// the setup's format (packColours' for colours, else texelBytes').
std::shared_ptr<const CubeImage> cubeTexels(const ProbeSetup& setup);
std::span<const uint8_t> cubeBytes(const CubeImage& img, TexelFormat f,
                                   std::vector<uint8_t>& packed);

// A parameterization's image at matched memory with face size n: RGBA32F texel ids
// (layer, i, j, 1), layer after layer, row j = 0 first.
struct MapImage {
  MapLayout layout;
  std::vector<float> rgba32f;
};
MapImage mapImageFor(Parameterization p, int faceSize);
std::optional<MapTexel> decodeMapTexel(const glm::vec4& v, const MapLayout& m);

// The texel a readback names: (face, i, j) from a texel id, or the face of a seed colour (i, j
// = 0); nothing when the value is not one the cube map holds.
std::optional<Texel> decodeTexelId(const glm::vec4& v, int size);
std::optional<Texel> decodeFaceColour(const glm::vec4& v);
// The render probe's texel: the one whose centre's direction (Table 8.19 backwards) the readback
// (x, y, z, 1) is, within kRenderTexelPrecision of a texel on each axis of its face.
std::optional<Texel> decodeRenderedTexel(const glm::vec4& v, int size);
// How far a drawn texel's direction may lie from its centre's, in texels of its face: the
// rasterizer's interpolation of the direction to the pixel's centre, which neither GL nor Vulkan
// bounds; 2^-4, Vulkan's least subTexelPrecisionBits, well inside the half texel a pixel-centre
// mistake moves every texel and the whole texels a mirrored, turned or swapped face moves them.
constexpr double kRenderTexelPrecision = 1.0 / 16;
std::optional<Texel> decodeTexel(ProbeKind k, const glm::vec4& v, int size);
// The mip probe's texel (face, i, j, level) of a chain whose level 0 is size x size: its level
// and the texel in it, or nothing for a value the chain does not hold (a blend of two levels).
struct MipTexel {
  Texel texel;
  int level;
};
std::optional<MipTexel> decodeMipTexel(const glm::vec4& v, int size);
// The gather probe's cube: component c of texel t of a size x size face holds a whole number
// that names t alone, each component packed another way (so that a tap read from the wrong
// component decodes as another texel), and none is 0 (so that a tap read as zero is no texel):
// c0 = (f n + j) n + i + 1, c1 = (f n + i) n + j + 1, c2 = (j n + i) 6 + f + 1,
// c3 = (i n + j) 6 + f + 1; exact in float up to n = 1672.
constexpr int kGatherMaxSize = 1672;
float gatherId(const Texel& t, int component, int size);
std::optional<Texel> decodeGatherId(float v, int component, int size);
// The components a gather method reads: builtin 0 and 1, blue-alpha 2 and 3.
std::pair<int, int> gatherComponents(Method m);
// The compare probes' depth cube: texel t of a size x size face holds m / 65535 for the 16-bit
// whole number m = 40503 k mod 2^16, k = (f n + j) n + i: a different depth for every texel up
// to 6 n^2 <= 2^16 (40503 is odd), and neighbours far apart, so that the texel compared decides
// the result. D16 stores m, D32F the float nearest m / 65535.
constexpr int kCompareMaxSize = 104;
// On a cube map array k counts on through the layers, (((l 6 + f) n + j) n + i): distinct while
// 6 n^2 layers <= 2^16.
uint16_t compareDepthCode(const Texel& t, int size, int layer = 0);
// The depth texel t (of array layer `layer`) holds in format f, exactly: m / 65535 (d16), that
// as a float (d32f).
double compareDepth(const Texel& t, int size, TexelFormat f, int layer = 0);
// A cube map array's texels, layer-face after layer-face (layer-face 6 l + f: GL 4.6 §8.5.3's
// "layer-faces", Vulkan's array layers of a cube array): layer l the probe's cube with its ids
// moved to name l too. Lookup and linear: (face, i, j, 1 + l), the alpha naming the layer;
// gather: each component's packed id plus l 6 n^2 (exact in float while (l + 1) 6 n^2 <= 2^24);
// compare: each texel's own depth in layer l (compareDepthCode's); mip: every level of the
// chain, level after level, each level's layer-faces (face + 6 l, i, j, level), the face channel
// naming the layer too.
std::vector<float> cubeArrayTexels(const CubeImage& cube, ProbeKind k, int layers);
// The most layers a cube map array of the probe's may have at face size n (gather's ids).
int maxCubeLayers(ProbeKind k, int faceSize);
// The value the probe's cube map holds at texel t: decodeTexel's inverse.
glm::vec4 encodeTexel(ProbeKind k, const Texel& t, int size);

}  // namespace envmap
