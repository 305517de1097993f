#include "rope/render/renderer.h"

#include "rope/render/errors.h"

#include <GL/osmesa.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <sstream>

namespace rope::render {
namespace {

// The GL entry points, fetched from OSMesa itself: if another libGL is linked into the process
// (e.g. through VTK's rendering modules), the gl* symbols would dispatch to it instead.
// The macro is laid out by hand: clang-format 14 does not settle on its backslashes.
// clang-format off
#define ROPE_GL_FUNCTIONS(X) \
  X(Clear) X(ClearColor) X(ClearDepth) X(ClipPlane) X(Color3f) X(ColorMaterial) X(ColorPointer) \
  X(CullFace) X(DepthFunc) X(DepthMask) X(Disable) X(DisableClientState) X(DrawArrays) \
  X(DrawElements) X(Enable) X(EnableClientState) X(Finish) X(Fogf) X(Fogfv) X(Fogi) X(FrontFace) \
  X(GetError) X(GetFloatv) X(GetString) X(Hint) X(LightModelfv) X(LightModeli) X(Lightfv) \
  X(LineWidth) X(LoadIdentity) X(LoadMatrixd) X(Materialfv) X(MatrixMode) X(NormalPointer) \
  X(PointSize) X(PolygonOffset) X(PopMatrix) X(PushMatrix) X(Scaled) X(ShadeModel) X(Translated) \
  X(VertexPointer) X(Viewport)
// clang-format on

struct Gl {
#define ROPE_GL_DECLARE(name) decltype(&::gl##name) name = nullptr;
  ROPE_GL_FUNCTIONS(ROPE_GL_DECLARE)
#undef ROPE_GL_DECLARE

  void load() {
#define ROPE_GL_LOAD(name)                                                          \
  name = reinterpret_cast<decltype(&::gl##name)>(OSMesaGetProcAddress("gl" #name)); \
  if (name == nullptr) throw RenderError("OSMesaGetProcAddress found no gl" #name);
    ROPE_GL_FUNCTIONS(ROPE_GL_LOAD)
#undef ROPE_GL_LOAD
  }
};

std::string num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

std::uint8_t toByte(float c) {
  return static_cast<std::uint8_t>(std::lround(std::clamp(c, 0.0F, 1.0F) * 255.0F));
}

// Column-major 4x4 matrices, as glLoadMatrixd expects.
Eigen::Matrix4d lookAt(const Camera& cam) {
  const Eigen::Vector3d f = cam.forward();
  const Eigen::Vector3d s = f.cross(cam.up).normalized();
  const Eigen::Vector3d u = s.cross(f);
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.block<1, 3>(0, 0) = s.transpose();
  m.block<1, 3>(1, 0) = u.transpose();
  m.block<1, 3>(2, 0) = -f.transpose();
  m(0, 3) = -s.dot(cam.eye);
  m(1, 3) = -u.dot(cam.eye);
  m(2, 3) = f.dot(cam.eye);
  return m;
}

Eigen::Matrix4d perspective(const Camera& cam, double aspect) {
  const double t = 1.0 / std::tan(cam.fov_y_deg * std::numbers::pi / 360.0);
  const double n = cam.near_m;
  const double f = cam.far_m;
  Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
  m(0, 0) = t / aspect;
  m(1, 1) = t;
  m(2, 2) = (f + n) / (n - f);
  m(2, 3) = 2.0 * f * n / (n - f);
  m(3, 2) = -1.0;
  return m;
}

// An open-addressing hash set of voxel cells packed into 64-bit keys (21 bits per axis, relative
// to the set's lowest cell): a few times faster than std::unordered_set here.
class CellSet {
 public:
  explicit CellSet(std::size_t n) {
    std::size_t cap = 16;
    while (cap < 2 * n + 1) cap *= 2;
    slots_.assign(cap, kEmpty);
    mask_ = cap - 1;
  }
  void insert(std::uint64_t key) {
    std::size_t i = hash(key) & mask_;
    while (slots_[i] != kEmpty && slots_[i] != key) i = (i + 1) & mask_;
    slots_[i] = key;
  }
  [[nodiscard]] bool contains(std::uint64_t key) const {
    std::size_t i = hash(key) & mask_;
    while (slots_[i] != kEmpty) {
      if (slots_[i] == key) return true;
      i = (i + 1) & mask_;
    }
    return false;
  }

 private:
  static constexpr std::uint64_t kEmpty = ~std::uint64_t{0};
  static std::size_t hash(std::uint64_t x) {  // splitmix64 finaliser
    x ^= x >> 30;
    x *= 0xBF58476D1CE4E5B9ULL;
    x ^= x >> 27;
    x *= 0x94D049BB133111EBULL;
    x ^= x >> 31;
    return static_cast<std::size_t>(x);
  }
  std::vector<std::uint64_t> slots_;
  std::size_t mask_ = 0;
};

// Interleaved quad vertices for the exposed, camera-facing faces of a voxel set.
struct VoxelVertex {
  float p[3];
  float n[3];
  std::uint8_t c[4];
};

// `keep`, when given, is the cut-away plane (a, b, c, d): voxels entirely where
// a x + b y + c z + d < 0 are left out (GL's clip plane trims the ones it crosses).
std::vector<VoxelVertex> voxelFaces(const VoxelSet& set, const Eigen::Vector3d& eye,
                                    const Eigen::Vector4d* keep) {
  if (set.centers.empty()) return {};
  const double s = set.size_m;
  // Cells are floor(centre / size); keys are packed relative to the lowest cell minus one, so
  // that the neighbours of every cell are representable too.
  std::vector<Eigen::Array3i> cells;
  cells.reserve(set.centers.size());
  Eigen::Array3d lo = Eigen::Array3d::Constant(1e300);
  Eigen::Array3d hi = Eigen::Array3d::Constant(-1e300);
  for (const Eigen::Vector3d& c : set.centers) {
    const Eigen::Array3d f = (c.array() / s).floor();
    lo = lo.min(f);
    hi = hi.max(f);
  }
  constexpr double kSpan = (1 << 21) - 3;
  if (((hi - lo) > kSpan).any()) {
    std::ostringstream v;
    v << s;
    throw InputError("", set.name + ".size_m", v.str(),
                     "the voxel set spans more than 2^21 voxels along an axis");
  }
  const Eigen::Array3d origin = lo - 1.0;
  for (const Eigen::Vector3d& c : set.centers) {
    cells.push_back(((c.array() / s).floor() - origin).cast<int>());
  }
  auto pack = [](const Eigen::Array3i& k) {
    return (static_cast<std::uint64_t>(k.x()) << 42) | (static_cast<std::uint64_t>(k.y()) << 21) |
           static_cast<std::uint64_t>(k.z());
  };
  CellSet occupied(cells.size());
  for (const Eigen::Array3i& k : cells) occupied.insert(pack(k));

  // Face k: axis k / 2, sign + for even k. Corners counter-clockwise seen from outside.
  static constexpr std::array<std::array<std::array<int, 3>, 4>, 6> kCorners = {{
      {{{1, -1, -1}, {1, 1, -1}, {1, 1, 1}, {1, -1, 1}}},
      {{{-1, -1, -1}, {-1, -1, 1}, {-1, 1, 1}, {-1, 1, -1}}},
      {{{-1, 1, -1}, {-1, 1, 1}, {1, 1, 1}, {1, 1, -1}}},
      {{{-1, -1, -1}, {1, -1, -1}, {1, -1, 1}, {-1, -1, 1}}},
      {{{-1, -1, 1}, {1, -1, 1}, {1, 1, 1}, {-1, 1, 1}}},
      {{{-1, -1, -1}, {-1, 1, -1}, {1, 1, -1}, {1, -1, -1}}},
  }};
  std::vector<VoxelVertex> out;
  out.reserve(set.centers.size() * 8);
  const double h = 0.5 * s;
  const double reach = keep != nullptr ? h * keep->head<3>().cwiseAbs().sum() : 0.0;
  for (std::size_t i = 0; i < set.centers.size(); ++i) {
    const Eigen::Vector3d& c = set.centers[i];
    if (keep != nullptr && keep->head<3>().dot(c) + (*keep)[3] + reach < 0.0) continue;
    const Eigen::Array3i& key = cells[i];
    const Color col = set.colors.empty() ? set.color : set.colors[i];
    const std::uint8_t rgb[4] = {toByte(col.r), toByte(col.g), toByte(col.b), 255};
    for (int k = 0; k < 6; ++k) {
      const int axis = k / 2;
      const int sign = (k % 2 == 0) ? 1 : -1;
      Eigen::Vector3d n = Eigen::Vector3d::Zero();
      n[axis] = sign;
      if ((eye - (c + h * n)).dot(n) <= 0.0) continue;  // faces away from the camera
      Eigen::Array3i nb = key;
      nb[axis] += sign;
      if (occupied.contains(pack(nb))) continue;  // hidden by the neighbour
      for (const auto& corner : kCorners[k]) {
        VoxelVertex v{};
        for (int d = 0; d < 3; ++d) {
          v.p[d] = static_cast<float>(c[d] + h * corner[d]);
          v.n[d] = static_cast<float>(n[d]);
        }
        std::copy(rgb, rgb + 4, v.c);
        out.push_back(v);
      }
    }
  }
  return out;
}

// A unit UV sphere as indexed triangles (positions double as normals).
struct SphereMesh {
  std::vector<float> vertices;
  std::vector<unsigned> indices;
};

SphereMesh unitSphere(int slices, int stacks) {
  SphereMesh m;
  for (int i = 0; i <= stacks; ++i) {
    const double theta = std::numbers::pi * i / stacks;
    for (int j = 0; j <= slices; ++j) {
      const double phi = 2.0 * std::numbers::pi * j / slices;
      m.vertices.push_back(static_cast<float>(std::sin(theta) * std::cos(phi)));
      m.vertices.push_back(static_cast<float>(std::sin(theta) * std::sin(phi)));
      m.vertices.push_back(static_cast<float>(std::cos(theta)));
    }
  }
  const auto row = static_cast<unsigned>(slices + 1);
  for (int i = 0; i < stacks; ++i) {
    for (int j = 0; j < slices; ++j) {
      const unsigned a = static_cast<unsigned>(i) * row + static_cast<unsigned>(j);
      const unsigned b = a + row;
      // Counter-clockwise seen from outside.
      m.indices.insert(m.indices.end(), {a, b, a + 1, a + 1, b, b + 1});
    }
  }
  return m;
}

}  // namespace

void RenderOptions::validate() const {
  if (width_px <= 0) throw InputError("", "width_px", std::to_string(width_px), "must be positive");
  if (height_px <= 0) {
    throw InputError("", "height_px", std::to_string(height_px), "must be positive");
  }
  if (supersample < 1 || supersample > 4) {
    throw InputError("", "supersample", std::to_string(supersample), "must be in [1, 4]");
  }
  if (!std::isfinite(clip_depth_fraction) || clip_depth_fraction < 0.0 ||
      clip_depth_fraction > 1.0) {
    throw InputError("", "clip_depth_fraction", num(clip_depth_fraction), "must be in [0, 1]");
  }
  if (!std::isfinite(ambient) || ambient < 0.0F) {
    throw InputError("", "ambient", num(ambient), "must be finite and non-negative");
  }
  if (!std::isfinite(depth_cue) || depth_cue < 0.0F || depth_cue >= 1.0F) {
    throw InputError("", "depth_cue", num(depth_cue), "must be in [0, 1)");
  }
  if (!std::isfinite(headlight) || headlight < 0.0F) {
    throw InputError("", "headlight", num(headlight), "must be finite and non-negative");
  }
}

struct Renderer::Impl {
  RenderOptions options;
  Gl gl;
  OSMesaContext context = nullptr;
  int buffer_width = 0;
  int buffer_height = 0;
  std::vector<std::uint8_t> buffer;  // RGBA, bottom row first
  SphereMesh sphere = unitSphere(32, 20);
  float max_line_width = 1.0F;
  float max_point_size = 1.0F;

  Impl() = default;
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;
  ~Impl() {
    if (context != nullptr) OSMesaDestroyContext(context);
  }

  void makeCurrent() {
    if (OSMesaMakeCurrent(context, buffer.data(), GL_UNSIGNED_BYTE, buffer_width, buffer_height) ==
        0) {
      throw RenderError("OSMesaMakeCurrent failed for a " + std::to_string(buffer_width) + "x" +
                        std::to_string(buffer_height) + " buffer");
    }
  }

  void drawMesh(const TriangleMesh& mesh, bool cull, bool clip) const;
  void drawVoxels(const VoxelSet& set, const Eigen::Vector3d& eye,
                  const Eigen::Vector4d* clip) const;
  void drawLines(const LineSet& set) const;
  void drawPolyline(const Polyline& line) const;
  void drawMarkers(const MarkerSet& set, const Camera& camera) const;
  // The phases of Renderer::render.
  void resetState() const;
  void beginFrame(const Camera& camera) const;
  [[nodiscard]] Eigen::Vector4d cutAwayAndFog(const Scene& scene, const Camera& camera,
                                              const Box& box) const;
  void drawLayers(const Scene& scene, const Camera& camera, const Box& box,
                  const Eigen::Vector4d& clip_plane) const;
  [[nodiscard]] Image downsample() const;
};

Renderer::Renderer(const RenderOptions& options) : impl_(std::make_unique<Impl>()) {
  options.validate();
  impl_->options = options;
  impl_->buffer_width = options.width_px * options.supersample;
  impl_->buffer_height = options.height_px * options.supersample;
  const int attribs[] = {OSMESA_FORMAT,
                         OSMESA_RGBA,
                         OSMESA_DEPTH_BITS,
                         24,
                         OSMESA_STENCIL_BITS,
                         0,
                         OSMESA_ACCUM_BITS,
                         0,
                         OSMESA_PROFILE,
                         OSMESA_COMPAT_PROFILE,
                         0};
  impl_->context = OSMesaCreateContextAttribs(attribs, nullptr);
  if (impl_->context == nullptr) {
    throw RenderError("OSMesaCreateContextAttribs failed (compat profile, RGBA, 24-bit depth)");
  }
  impl_->gl.load();
  const Gl& gl = impl_->gl;
  int max_w = 0;
  int max_h = 0;
  // The limits can be queried before a buffer is bound only through a current context: bind a
  // 1x1 buffer first.
  impl_->buffer.assign(4, 0);
  const int w = impl_->buffer_width;
  const int h = impl_->buffer_height;
  impl_->buffer_width = 1;
  impl_->buffer_height = 1;
  impl_->makeCurrent();
  if (gl.GetString(GL_RENDERER) == nullptr) {
    throw RenderError("OSMesa's context answers no GL_RENDERER");
  }
  OSMesaGetIntegerv(OSMESA_MAX_WIDTH, &max_w);
  OSMesaGetIntegerv(OSMESA_MAX_HEIGHT, &max_h);
  if (w > max_w) {
    throw InputError("", "width_px", std::to_string(options.width_px),
                     "width x supersample exceeds OSMesa's maximum of " + std::to_string(max_w));
  }
  if (h > max_h) {
    throw InputError("", "height_px", std::to_string(options.height_px),
                     "height x supersample exceeds OSMesa's maximum of " + std::to_string(max_h));
  }
  impl_->buffer_width = w;
  impl_->buffer_height = h;
  impl_->buffer.assign(static_cast<std::size_t>(w) * h * 4, 0);
  impl_->makeCurrent();
  GLfloat range[2] = {1.0F, 1.0F};
  gl.GetFloatv(GL_ALIASED_LINE_WIDTH_RANGE, range);
  impl_->max_line_width = range[1];
  gl.GetFloatv(GL_ALIASED_POINT_SIZE_RANGE, range);
  impl_->max_point_size = range[1];
}

Renderer::~Renderer() = default;

const RenderOptions& Renderer::options() const { return impl_->options; }

std::string Renderer::glRenderer() {
  impl_->makeCurrent();
  const auto* s = reinterpret_cast<const char*>(impl_->gl.GetString(GL_RENDERER));
  return s != nullptr ? s : "";
}

Image Renderer::render(const Scene& scene, CameraPreset preset) {
  const RenderOptions& o = impl_->options;
  return render(scene,
                fitCamera(preset, scene.bounds(), static_cast<double>(o.width_px) / o.height_px));
}

void Renderer::Impl::drawMesh(const TriangleMesh& mesh, bool cull, bool clip) const {
  if (mesh.triangles.empty()) return;
  std::vector<Eigen::Vector3f> computed;
  const std::vector<Eigen::Vector3f>* normals = &mesh.normals;
  if (mesh.normals.empty()) {
    TriangleMesh copy;
    copy.vertices = mesh.vertices;
    copy.triangles = mesh.triangles;
    copy.computeNormals();
    computed = std::move(copy.normals);
    normals = &computed;
  }
  if (cull) {
    gl.Enable(GL_CULL_FACE);
    gl.CullFace(GL_BACK);
  }
  if (clip) gl.Enable(GL_CLIP_PLANE0);
  if (!mesh.crop.empty()) {
    // Planes 1-6 keep the inside of the crop box; given in world coordinates (the modelview is
    // the view matrix here).
    for (int axis = 0; axis < 3; ++axis) {
      Eigen::Vector4d lower = Eigen::Vector4d::Zero();
      lower[axis] = 1.0;
      lower[3] = -mesh.crop.min[axis];
      Eigen::Vector4d upper = Eigen::Vector4d::Zero();
      upper[axis] = -1.0;
      upper[3] = mesh.crop.max[axis];
      gl.ClipPlane(GL_CLIP_PLANE1 + 2 * axis, lower.data());
      gl.ClipPlane(GL_CLIP_PLANE2 + 2 * axis, upper.data());
    }
    for (int i = 1; i <= 6; ++i) gl.Enable(GL_CLIP_PLANE0 + i);
  }
  gl.Enable(GL_LIGHTING);
  gl.LightModeli(GL_LIGHT_MODEL_TWO_SIDE, GL_TRUE);
  // Push the walls back a little so that lines lying on them win the depth test.
  gl.Enable(GL_POLYGON_OFFSET_FILL);
  gl.PolygonOffset(1.0F, 2.0F);
  gl.Color3f(mesh.color.r, mesh.color.g, mesh.color.b);
  gl.EnableClientState(GL_VERTEX_ARRAY);
  gl.EnableClientState(GL_NORMAL_ARRAY);
  gl.VertexPointer(3, GL_FLOAT, sizeof(Eigen::Vector3f), mesh.vertices.data());
  gl.NormalPointer(GL_FLOAT, sizeof(Eigen::Vector3f), normals->data());
  static_assert(sizeof(Eigen::Vector3i) == 3 * sizeof(GLuint));
  gl.DrawElements(GL_TRIANGLES, static_cast<GLsizei>(mesh.triangles.size() * 3), GL_UNSIGNED_INT,
                  mesh.triangles.data());
  gl.DisableClientState(GL_NORMAL_ARRAY);
  gl.DisableClientState(GL_VERTEX_ARRAY);
  gl.Disable(GL_POLYGON_OFFSET_FILL);
  gl.LightModeli(GL_LIGHT_MODEL_TWO_SIDE, GL_FALSE);
  gl.Disable(GL_LIGHTING);
  for (int i = 0; i <= 6; ++i) gl.Disable(GL_CLIP_PLANE0 + i);
  gl.Disable(GL_CULL_FACE);
}

void Renderer::Impl::drawVoxels(const VoxelSet& set, const Eigen::Vector3d& eye,
                                const Eigen::Vector4d* clip) const {
  const std::vector<VoxelVertex> quads = voxelFaces(set, eye, clip);
  if (quads.empty()) return;
  if (clip != nullptr) gl.Enable(GL_CLIP_PLANE0);
  gl.Enable(GL_LIGHTING);
  gl.Enable(GL_POLYGON_OFFSET_FILL);
  gl.PolygonOffset(1.0F, 2.0F);
  gl.EnableClientState(GL_VERTEX_ARRAY);
  gl.EnableClientState(GL_NORMAL_ARRAY);
  gl.EnableClientState(GL_COLOR_ARRAY);
  gl.VertexPointer(3, GL_FLOAT, sizeof(VoxelVertex), quads.front().p);
  gl.NormalPointer(GL_FLOAT, sizeof(VoxelVertex), quads.front().n);
  gl.ColorPointer(4, GL_UNSIGNED_BYTE, sizeof(VoxelVertex), quads.front().c);
  gl.DrawArrays(GL_QUADS, 0, static_cast<GLsizei>(quads.size()));
  gl.DisableClientState(GL_COLOR_ARRAY);
  gl.DisableClientState(GL_NORMAL_ARRAY);
  gl.DisableClientState(GL_VERTEX_ARRAY);
  gl.Disable(GL_POLYGON_OFFSET_FILL);
  gl.Disable(GL_LIGHTING);
  gl.Disable(GL_CLIP_PLANE0);
}

void Renderer::Impl::drawLines(const LineSet& set) const {
  if (set.segments.empty()) return;
  std::vector<float> v;
  v.reserve(set.segments.size() * 6);
  for (const auto& [a, b] : set.segments) {
    for (int d = 0; d < 3; ++d) v.push_back(static_cast<float>(a[d]));
    for (int d = 0; d < 3; ++d) v.push_back(static_cast<float>(b[d]));
  }
  gl.LineWidth(std::min(set.width_px * static_cast<float>(options.supersample), max_line_width));
  gl.Color3f(set.color.r, set.color.g, set.color.b);
  gl.DepthMask(GL_FALSE);  // lines hide no later line layer (see drawPolyline)
  gl.EnableClientState(GL_VERTEX_ARRAY);
  gl.VertexPointer(3, GL_FLOAT, 0, v.data());
  gl.DrawArrays(GL_LINES, 0, static_cast<GLsizei>(v.size() / 3));
  gl.DisableClientState(GL_VERTEX_ARRAY);
  gl.DepthMask(GL_TRUE);
}

void Renderer::Impl::drawPolyline(const Polyline& line) const {
  if (line.points.empty()) return;
  std::vector<float> v;
  v.reserve(line.points.size() * 3);
  for (const Eigen::Vector3d& p : line.points) {
    for (int d = 0; d < 3; ++d) v.push_back(static_cast<float>(p[d]));
  }
  const float w = line.width_px * static_cast<float>(options.supersample);
  gl.Color3f(line.color.r, line.color.g, line.color.b);
  // No depth writes: walls and voxels still hide the path, but a later line layer is drawn over
  // it wherever they overlap (the rope path over the flown trajectory that follows it), instead
  // of the two interleaving by a few millimetres of depth.
  gl.DepthMask(GL_FALSE);
  gl.EnableClientState(GL_VERTEX_ARRAY);
  gl.VertexPointer(3, GL_FLOAT, 0, v.data());
  gl.LineWidth(std::min(w, max_line_width));
  if (line.points.size() >= 2) gl.DrawArrays(GL_LINE_STRIP, 0, static_cast<GLsizei>(v.size() / 3));
  // Fill the gaps that wide line segments leave at the joints.
  gl.PointSize(std::min(w, max_point_size));
  gl.DrawArrays(GL_POINTS, 0, static_cast<GLsizei>(v.size() / 3));
  gl.DisableClientState(GL_VERTEX_ARRAY);
  gl.DepthMask(GL_TRUE);
}

void Renderer::Impl::drawMarkers(const MarkerSet& set, const Camera& camera) const {
  if (set.points.empty()) return;
  // Metres per output pixel at unit depth: a sphere at depth z spans radius / (z * this) pixels.
  const double pixel_at_unit_depth =
      2.0 * std::tan(camera.fov_y_deg * std::numbers::pi / 360.0) / options.height_px;
  const Eigen::Vector3d fwd = camera.forward();
  gl.Enable(GL_LIGHTING);
  gl.Enable(GL_CULL_FACE);
  gl.CullFace(GL_BACK);
  gl.Color3f(set.color.r, set.color.g, set.color.b);
  gl.EnableClientState(GL_VERTEX_ARRAY);
  gl.EnableClientState(GL_NORMAL_ARRAY);
  gl.VertexPointer(3, GL_FLOAT, 0, sphere.vertices.data());
  gl.NormalPointer(GL_FLOAT, 0, sphere.vertices.data());
  for (const Eigen::Vector3d& p : set.points) {
    const double depth = std::max((p - camera.eye).dot(fwd), 0.0);
    const double radius = std::max(set.radius_m, set.min_radius_px * depth * pixel_at_unit_depth);
    gl.PushMatrix();
    gl.Translated(p.x(), p.y(), p.z());
    gl.Scaled(radius, radius, radius);
    gl.DrawElements(GL_TRIANGLES, static_cast<GLsizei>(sphere.indices.size()), GL_UNSIGNED_INT,
                    sphere.indices.data());
    gl.PopMatrix();
  }
  gl.DisableClientState(GL_NORMAL_ARRAY);
  gl.DisableClientState(GL_VERTEX_ARRAY);
  gl.Disable(GL_CULL_FACE);
  gl.Disable(GL_LIGHTING);
}

Image Renderer::render(const Scene& scene, const Camera& camera) {
  scene.validate();
  camera.validate();
  Impl& im = *impl_;
  im.makeCurrent();
  im.resetState();
  im.beginFrame(camera);
  const Box box = scene.bounds();
  const Eigen::Vector4d clip_plane = im.cutAwayAndFog(scene, camera, box);
  im.drawLayers(scene, camera, box, clip_plane);
  im.gl.Finish();
  const GLenum err = im.gl.GetError();
  if (err != GL_NO_ERROR) {
    throw RenderError("OpenGL error " + std::to_string(err) + " while rendering");
  }
  return im.downsample();
}

// A clean state whatever an earlier call left (drawing ends by undoing its changes, but an
// exception may have cut it short).
void Renderer::Impl::resetState() const {
  gl.Disable(GL_CULL_FACE);
  gl.Disable(GL_LIGHTING);
  for (int i = 0; i <= 6; ++i) gl.Disable(GL_CLIP_PLANE0 + i);
  gl.Disable(GL_FOG);
  gl.Disable(GL_POLYGON_OFFSET_FILL);
  gl.DepthMask(GL_TRUE);
  gl.DisableClientState(GL_VERTEX_ARRAY);
  gl.DisableClientState(GL_NORMAL_ARRAY);
  gl.DisableClientState(GL_COLOR_ARRAY);
  gl.MatrixMode(GL_MODELVIEW);
  gl.LoadIdentity();
  (void)gl.GetError();
}

// The cleared buffer, the projection, the headlight and the view matrix.
void Renderer::Impl::beginFrame(const Camera& camera) const {
  const RenderOptions& o = options;
  gl.Viewport(0, 0, buffer_width, buffer_height);
  gl.ClearColor(o.background.r, o.background.g, o.background.b, 1.0F);
  gl.ClearDepth(1.0);
  gl.Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  gl.Enable(GL_DEPTH_TEST);
  gl.DepthFunc(GL_LEQUAL);  // at equal depth, later layers (paths over trees) win
  gl.Disable(GL_BLEND);
  gl.Disable(GL_DITHER);
  gl.ShadeModel(GL_SMOOTH);
  gl.FrontFace(GL_CCW);
  gl.Enable(GL_NORMALIZE);

  gl.MatrixMode(GL_PROJECTION);
  const Eigen::Matrix4d proj = perspective(camera, static_cast<double>(o.width_px) / o.height_px);
  gl.LoadMatrixd(proj.data());
  gl.MatrixMode(GL_MODELVIEW);
  gl.LoadIdentity();

  // Headlight: a directional light from the camera, tilted a little up and to the left so that
  // faces at equal angles to the view axis still shade differently. Set in eye coordinates.
  const GLfloat zero[4] = {0.0F, 0.0F, 0.0F, 1.0F};
  const Eigen::Vector3f to_light = Eigen::Vector3f(-0.3F, 0.45F, 1.0F).normalized();
  const GLfloat light_dir[4] = {to_light.x(), to_light.y(), to_light.z(), 0.0F};
  const GLfloat diffuse[4] = {o.headlight, o.headlight, o.headlight, 1.0F};
  const GLfloat ambient[4] = {o.ambient, o.ambient, o.ambient, 1.0F};
  gl.Lightfv(GL_LIGHT0, GL_POSITION, light_dir);
  gl.Lightfv(GL_LIGHT0, GL_DIFFUSE, diffuse);
  gl.Lightfv(GL_LIGHT0, GL_AMBIENT, zero);
  gl.Lightfv(GL_LIGHT0, GL_SPECULAR, zero);
  gl.LightModelfv(GL_LIGHT_MODEL_AMBIENT, ambient);
  gl.Enable(GL_LIGHT0);
  gl.Enable(GL_COLOR_MATERIAL);
  gl.ColorMaterial(GL_FRONT_AND_BACK, GL_AMBIENT_AND_DIFFUSE);
  const GLfloat no_specular[4] = {0.0F, 0.0F, 0.0F, 1.0F};
  gl.Materialfv(GL_FRONT_AND_BACK, GL_SPECULAR, no_specular);

  const Eigen::Matrix4d view = lookAt(camera);
  gl.LoadMatrixd(view.data());
}

// The cut-away plane: perpendicular to the view axis, at clip_depth_fraction of the visible
// box's depth; it keeps what lies beyond it. Given in world coordinates (the modelview is the
// view matrix while it is set). The scene's own cut plane replaces it. Sets up the depth cue's
// fog over the same depth range.
Eigen::Vector4d Renderer::Impl::cutAwayAndFog(const Scene& scene, const Camera& camera,
                                              const Box& box) const {
  const RenderOptions& o = options;
  const Eigen::Vector3d fwd = camera.forward();
  Eigen::Vector4d clip_plane = Eigen::Vector4d::Zero();
  if (!box.empty()) {
    double near_depth = 1e300;
    double far_depth = -1e300;
    for (int i = 0; i < 8; ++i) {
      const Eigen::Vector3d corner((i & 1) ? box.max.x() : box.min.x(),
                                   (i & 2) ? box.max.y() : box.min.y(),
                                   (i & 4) ? box.max.z() : box.min.z());
      const double d = (corner - camera.eye).dot(fwd);
      near_depth = std::min(near_depth, d);
      far_depth = std::max(far_depth, d);
    }
    const double depth = near_depth + o.clip_depth_fraction * (far_depth - near_depth);
    if (o.depth_cue > 0.0F) {
      // Linear fog towards the background: factor 1 at the box's nearest corner, 1 - depth_cue
      // at its farthest.
      const GLfloat fog_color[4] = {o.background.r, o.background.g, o.background.b, 1.0F};
      gl.Fogi(GL_FOG_MODE, GL_LINEAR);
      gl.Fogfv(GL_FOG_COLOR, fog_color);
      gl.Fogf(GL_FOG_START, static_cast<GLfloat>(near_depth));
      gl.Fogf(GL_FOG_END, static_cast<GLfloat>(near_depth + std::max(far_depth - near_depth, 1e-6) /
                                                                o.depth_cue));
      gl.Hint(GL_FOG_HINT, GL_NICEST);
    }
    clip_plane = Eigen::Vector4d(fwd.x(), fwd.y(), fwd.z(), -(fwd.dot(camera.eye) + depth));
  }
  if (scene.cut_plane) clip_plane = *scene.cut_plane;
  gl.ClipPlane(GL_CLIP_PLANE0, clip_plane.data());
  return clip_plane;
}

// Meshes and voxels (fogged, cut away as the options say), then lines, paths and markers:
// depth-tested layers first, then the on_top ones over everything, in the same order.
void Renderer::Impl::drawLayers(const Scene& scene, const Camera& camera, const Box& box,
                                const Eigen::Vector4d& clip_plane) const {
  const RenderOptions& o = options;
  const bool has_box = !box.empty();
  const bool cull_mesh = !scene.cut_plane && o.cut_away == CutAway::kBackFaces;
  const bool clip_mesh = scene.cut_plane || o.cut_away == CutAway::kNearHalf;
  const bool clip_voxels = scene.cut_plane || o.cut_away != CutAway::kNone;
  if (o.depth_cue > 0.0F && has_box) gl.Enable(GL_FOG);
  for (const auto& l : scene.meshes) {
    if (l.visible) drawMesh(l, cull_mesh, clip_mesh);
  }
  for (const auto& l : scene.voxels) {
    if (l.visible) {
      const bool has_plane = scene.cut_plane || has_box;
      drawVoxels(l, camera.eye, clip_voxels && has_plane ? &clip_plane : nullptr);
    }
  }
  gl.Disable(GL_FOG);
  for (const bool on_top : {false, true}) {
    if (on_top) gl.Disable(GL_DEPTH_TEST);
    for (const auto& l : scene.lines) {
      if (l.visible && l.on_top == on_top) drawLines(l);
    }
    for (const auto& l : scene.polylines) {
      if (l.visible && l.on_top == on_top) drawPolyline(l);
    }
    for (const auto& l : scene.markers) {
      if (l.visible && l.on_top == on_top) drawMarkers(l, camera);
    }
  }
}

// Box-filters the supersampled buffer (bottom row first) into the top-down RGB image.
Image Renderer::Impl::downsample() const {
  const RenderOptions& o = options;
  const int s = o.supersample;
  const int n = s * s;
  Image image(o.width_px, o.height_px, 3);
  for (int y = 0; y < o.height_px; ++y) {
    for (int x = 0; x < o.width_px; ++x) {
      int sum[3] = {0, 0, 0};
      for (int j = 0; j < s; ++j) {
        const int row = buffer_height - 1 - (y * s + j);
        const std::uint8_t* src =
            buffer.data() + (static_cast<std::size_t>(row) * buffer_width + x * s) * 4;
        for (int i = 0; i < s; ++i) {
          for (int c = 0; c < 3; ++c) sum[c] += src[i * 4 + c];
        }
      }
      std::uint8_t* dst = image.at(x, y);
      for (int c = 0; c < 3; ++c) dst[c] = static_cast<std::uint8_t>((sum[c] + n / 2) / n);
    }
  }
  return image;
}

}  // namespace rope::render
