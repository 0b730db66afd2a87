#include "gecco/render/scene.hpp"

#include <GL/osmesa.h>
#include <GL/gl.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <fmt/format.h>

#include <algorithm>
#include <assimp/Importer.hpp>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "gecco/core/error.hpp"
#include "gecco/render/side_view.hpp"

namespace gecco::render {

Camera parseCamera(const std::string& name) {
  if (name == "side") return Camera::Side;
  if (name == "follow") return Camera::Follow;
  if (name == "top") return Camera::Top;
  throw Error("unknown camera '" + name + "' (choose side, follow or top)");
}

const char* cameraName(Camera c) {
  switch (c) {
    case Camera::Side: return "side";
    case Camera::Follow: return "follow";
    case Camera::Top: return "top";
  }
  return "?";
}

void validate(const RenderOptions& o) {
  if (o.width < 16 || o.height < 16 || o.width > 4096 || o.height > 4096 || o.width % 2 || o.height % 2)
    throw Error(fmt::format("frame size {}x{}: width and height must be even and within 16..4096", o.width, o.height));
  if (!(o.fps > 0.0 && o.fps <= 240.0)) throw Error(fmt::format("fps {} is outside (0, 240]", o.fps));
  if (o.supersample < 1 || o.supersample > 4) throw Error(fmt::format("supersample {} is outside 1..4", o.supersample));
  if (!(o.hold_end >= 0.0 && o.hold_end <= 10.0)) throw Error(fmt::format("hold_end {} s is outside 0..10", o.hold_end));
  if (static_cast<long long>(o.width) * o.height * o.supersample * o.supersample > 4096LL * 4096LL)
    throw Error("frame size times supersample exceeds 4096 x 4096 pixels");
}

int frameCount(const eval::TrialTrace& tr, const RenderOptions& o) {
  if (tr.steps.empty()) return 0;
  const double end = tr.steps.back().time;
  // The small slack keeps a frame whose time is the last step's despite rounding of k / fps.
  return static_cast<int>(std::floor(end * o.fps + 1e-6)) + 1 + static_cast<int>(std::lround(o.hold_end * o.fps));
}

terrain::Rgb SceneRenderer::baseColor() { return {235, 110, 20}; }

namespace {

struct Color {
  float r, g, b;
};

Color rgb(const terrain::Rgb& c) { return {c.r / 255.f, c.g / 255.f, c.b / 255.f}; }

Color scaled(Color c, float s) { return {std::min(1.f, c.r * s), std::min(1.f, c.g * s), std::min(1.f, c.b * s)}; }

/// Triangles with a normal and a colour per vertex, in the frame they are drawn in.
struct Mesh {
  std::vector<float> pos, nrm, col;

  void vertex(const Vec3& p, const Vec3& n, Color c) {
    pos.insert(pos.end(), {float(p.x()), float(p.y()), float(p.z())});
    nrm.insert(nrm.end(), {float(n.x()), float(n.y()), float(n.z())});
    col.insert(col.end(), {c.r, c.g, c.b});
  }
  void triangle(const Vec3& a, const Vec3& b, const Vec3& c, Color k) {
    Vec3 n = (b - a).cross(c - a);
    if (n.norm() < 1e-15) return;
    n.normalize();
    vertex(a, n, k);
    vertex(b, n, k);
    vertex(c, n, k);
  }
  void quad(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d, Color k) {
    triangle(a, b, c, k);
    triangle(a, c, d, k);
  }
  std::size_t vertices() const { return pos.size() / 3; }
};

// The ground is tiled in squares of this size, two shades, so that motion reads on flat ground.
constexpr double kTile = 0.25;

Color checker(Color c, double x, double y) {
  const long i = std::lround(std::floor(x / kTile)) + std::lround(std::floor(y / kTile));
  return (i % 2 == 0) ? c : scaled(c, 0.9f);
}

Color kindColor(terrain::SurfaceKind k) {
  using K = terrain::SurfaceKind;
  switch (k) {
    case K::Ground: return {0.62f, 0.64f, 0.60f};
    case K::Platform: return {0.70f, 0.70f, 0.66f};
    case K::Stair: return {0.78f, 0.72f, 0.60f};
    case K::Stone: return {0.66f, 0.60f, 0.52f};
    case K::Beam: return {0.74f, 0.58f, 0.40f};
    case K::Slope: return {0.60f, 0.68f, 0.58f};
    case K::Rough: return {0.55f, 0.63f, 0.50f};
    case K::Pit: return {0.30f, 0.30f, 0.32f};
    case K::Wall: return {0.55f, 0.55f, 0.62f};
  }
  return {0.6f, 0.6f, 0.6f};
}

void addBox(Mesh& m, const Iso3& T, const Vec3& half, Color c, bool tile_top) {
  auto P = [&](double x, double y, double z) -> Vec3 { return T * Vec3(x * half.x(), y * half.y(), z * half.z()); };
  // Sides and bottom, wound outwards.
  m.quad(P(-1, -1, -1), P(-1, 1, -1), P(1, 1, -1), P(1, -1, -1), scaled(c, 0.8f));
  m.quad(P(-1, -1, -1), P(1, -1, -1), P(1, -1, 1), P(-1, -1, 1), scaled(c, 0.85f));
  m.quad(P(1, 1, -1), P(-1, 1, -1), P(-1, 1, 1), P(1, 1, 1), scaled(c, 0.85f));
  m.quad(P(1, -1, -1), P(1, 1, -1), P(1, 1, 1), P(1, -1, 1), scaled(c, 0.85f));
  m.quad(P(-1, 1, -1), P(-1, -1, -1), P(-1, -1, 1), P(-1, 1, 1), scaled(c, 0.85f));
  if (!tile_top) {
    m.quad(P(-1, -1, 1), P(1, -1, 1), P(1, 1, 1), P(-1, 1, 1), c);
    return;
  }
  const int nx = std::clamp(static_cast<int>(std::ceil(2 * half.x() / kTile)), 1, 400);
  const int ny = std::clamp(static_cast<int>(std::ceil(2 * half.y() / kTile)), 1, 400);
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j) {
      const double x0 = -1 + 2.0 * i / nx, x1 = -1 + 2.0 * (i + 1) / nx;
      const double y0 = -1 + 2.0 * j / ny, y1 = -1 + 2.0 * (j + 1) / ny;
      const Vec3 mid = P(0.5 * (x0 + x1), 0.5 * (y0 + y1), 1);
      m.quad(P(x0, y0, 1), P(x1, y0, 1), P(x1, y1, 1), P(x0, y1, 1), checker(c, mid.x(), mid.y()));
    }
}

void addCylinder(Mesh& m, const Iso3& T, double r, double len, Color c, int n = 20) {
  const Mat3 R = T.linear();
  for (int i = 0; i < n; ++i) {
    const double a0 = 2 * M_PI * i / n, a1 = 2 * M_PI * (i + 1) / n;
    const Vec3 d0(std::cos(a0), std::sin(a0), 0), d1(std::cos(a1), std::sin(a1), 0);
    const Vec3 b0 = T * Vec3(r * d0.x(), r * d0.y(), -len / 2), b1 = T * Vec3(r * d1.x(), r * d1.y(), -len / 2);
    const Vec3 t0 = T * Vec3(r * d0.x(), r * d0.y(), len / 2), t1 = T * Vec3(r * d1.x(), r * d1.y(), len / 2);
    const Vec3 n0 = R * d0, n1 = R * d1;
    m.vertex(b0, n0, c), m.vertex(b1, n1, c), m.vertex(t1, n1, c);
    m.vertex(b0, n0, c), m.vertex(t1, n1, c), m.vertex(t0, n0, c);
    m.triangle(T * Vec3(0, 0, len / 2), t0, t1, c);
    m.triangle(T * Vec3(0, 0, -len / 2), b1, b0, c);
  }
}

void addSphere(Mesh& m, const Vec3& center, double r, Color c, int n = 16) {
  auto P = [&](int i, int j) {
    const double th = M_PI * i / (n / 2), ph = 2 * M_PI * j / n;
    return Vec3(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th));
  };
  for (int i = 0; i < n / 2; ++i)
    for (int j = 0; j < n; ++j) {
      const Vec3 a = P(i, j), b = P(i + 1, j), d = P(i + 1, j + 1), e = P(i, j + 1);
      m.vertex(center + r * a, a, c), m.vertex(center + r * b, b, c), m.vertex(center + r * d, d, c);
      m.vertex(center + r * a, a, c), m.vertex(center + r * d, d, c), m.vertex(center + r * e, e, c);
    }
}

/// A flat ring in the horizontal plane (a contact target), normals up.
void addRing(Mesh& m, const Vec3& center, double r_in, double r_out, Color c, int n = 32) {
  const Vec3 up = Vec3::UnitZ();
  for (int i = 0; i < n; ++i) {
    const double a0 = 2 * M_PI * i / n, a1 = 2 * M_PI * (i + 1) / n;
    const Vec3 d0(std::cos(a0), std::sin(a0), 0), d1(std::cos(a1), std::sin(a1), 0);
    m.vertex(center + r_in * d0, up, c), m.vertex(center + r_out * d0, up, c), m.vertex(center + r_out * d1, up, c);
    m.vertex(center + r_in * d0, up, c), m.vertex(center + r_out * d1, up, c), m.vertex(center + r_in * d1, up, c);
  }
}

void addMeshFile(Mesh& m, const Iso3& T, const std::filesystem::path& file, const Vec3& scale, Color c) {
  Assimp::Importer importer;
  // As the robot loader reads it: URDF meshes are in the link frame as written (ANYmal's are Z_UP).
  importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
  const aiScene* scene =
      importer.ReadFile(file.string(), aiProcess_Triangulate | aiProcess_PreTransformVertices | aiProcess_GenSmoothNormals);
  if (scene == nullptr || scene->mNumMeshes == 0)
    throw Error("visual mesh '" + file.string() + "': " + (scene == nullptr ? importer.GetErrorString() : "no meshes"));
  const Mat3 R = T.linear();
  for (unsigned mi = 0; mi < scene->mNumMeshes; ++mi) {
    const aiMesh* mesh = scene->mMeshes[mi];
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      if (face.mNumIndices != 3) continue;
      for (unsigned k = 0; k < 3; ++k) {
        const aiVector3D& v = mesh->mVertices[face.mIndices[k]];
        Vec3 n = Vec3::UnitZ();
        if (mesh->mNormals) {
          const aiVector3D& a = mesh->mNormals[face.mIndices[k]];
          // A non-uniform scale turns normals by its inverse.
          n = R * Vec3(a.x / scale.x(), a.y / scale.y(), a.z / scale.z()).normalized();
        }
        m.vertex(T * Vec3(v.x * scale.x(), v.y * scale.y(), v.z * scale.z()), n, c);
      }
    }
  }
}

void addShape(Mesh& m, const robot::Shape& s, Color c) {
  switch (s.type) {
    case robot::ShapeType::Box: addBox(m, s.T_BS, 0.5 * s.size, c, false); break;
    case robot::ShapeType::Cylinder: addCylinder(m, s.T_BS, s.size.x(), s.size.y(), c); break;
    case robot::ShapeType::Sphere: addSphere(m, s.T_BS.translation(), s.size.x(), c); break;
    case robot::ShapeType::ConvexHull:
      if (!s.mesh_file.empty()) addMeshFile(m, s.T_BS, s.mesh_file, s.mesh_scale, c);
      break;
  }
}

Mesh terrainMesh(const terrain::Geometry& g) {
  Mesh m;
  for (const auto& b : g.boxes) {
    Iso3 T = Iso3::Identity();
    T.translation() = b.center;
    T.linear() = b.orientation().toRotationMatrix();
    addBox(m, T, b.half_extents, kindColor(b.kind), true);
  }
  for (const auto& h : g.heightfields) {
    const Color base = kindColor(h.kind);
    auto P = [&](int ix, int iy) {
      return Vec3(h.origin.x() + ix * h.spacing, h.origin.y() + iy * h.spacing, h.height(ix, iy));
    };
    auto N = [&](int ix, int iy) {
      const int x0 = std::max(ix - 1, 0), x1 = std::min(ix + 1, h.nx - 1);
      const int y0 = std::max(iy - 1, 0), y1 = std::min(iy + 1, h.ny - 1);
      const double dx = (h.height(x1, iy) - h.height(x0, iy)) / ((x1 - x0) * h.spacing);
      const double dy = (h.height(ix, y1) - h.height(ix, y0)) / ((y1 - y0) * h.spacing);
      return Vec3(-dx, -dy, 1.0).normalized();
    };
    const double lo = h.minHeight(), span = std::max(h.maxHeight() - lo, 1e-6);
    auto C = [&](int ix, int iy) {
      const Vec3 p = P(ix, iy);
      return checker(scaled(base, float(0.8 + 0.35 * (p.z() - lo) / span)), p.x(), p.y());
    };
    auto V = [&](int ix, int iy) { m.vertex(P(ix, iy), N(ix, iy), C(ix, iy)); };
    // The split of geometry.hpp: along the diagonal from (ix, iy) to (ix+1, iy+1).
    for (int iy = 0; iy + 1 < h.ny; ++iy)
      for (int ix = 0; ix + 1 < h.nx; ++ix) {
        V(ix, iy), V(ix + 1, iy), V(ix + 1, iy + 1);
        V(ix, iy), V(ix + 1, iy + 1), V(ix, iy + 1);
      }
  }
  for (const auto& t : g.meshes)
    for (const auto& tri : t.triangles)
      m.triangle(t.vertices[tri[0]], t.vertices[tri[1]], t.vertices[tri[2]], kindColor(t.kind));
  return m;
}

void drawMesh(const Mesh& m) {
  if (m.pos.empty()) return;
  glVertexPointer(3, GL_FLOAT, 0, m.pos.data());
  glNormalPointer(GL_FLOAT, 0, m.nrm.data());
  glColorPointer(3, GL_FLOAT, 0, m.col.data());
  glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(m.vertices()));
}

/// A column-major 4x4 matrix as GL takes it.
using Mat4 = Eigen::Matrix4d;

Mat4 perspective(double fovy, double aspect, double near, double far) {
  const double f = 1.0 / std::tan(fovy / 2);
  Mat4 P = Mat4::Zero();
  P(0, 0) = f / aspect;
  P(1, 1) = f;
  P(2, 2) = (far + near) / (near - far);
  P(2, 3) = 2 * far * near / (near - far);
  P(3, 2) = -1;
  return P;
}

Mat4 lookAt(const Vec3& eye, const Vec3& target, const Vec3& up) {
  const Vec3 f = (target - eye).normalized();
  const Vec3 s = f.cross(up).normalized();
  const Vec3 u = s.cross(f);
  Mat4 V = Mat4::Identity();
  V.block<1, 3>(0, 0) = s.transpose();
  V.block<1, 3>(1, 0) = u.transpose();
  V.block<1, 3>(2, 0) = -f.transpose();
  V(0, 3) = -s.dot(eye);
  V(1, 3) = -u.dot(eye);
  V(2, 3) = f.dot(eye);
  return V;
}

}  // namespace

struct SceneRenderer::Impl {
  robot::Robot robot;  // a copy: the renderer may outlive the caller's
  terrain::Course course;
  std::vector<Mesh> bodies;  // per body, in its frame
  GLuint terrain_list = 0;
  std::vector<GLuint> body_lists;
  OSMesaContext ctx = nullptr;
  int w = 0, h = 0;  // drawing size (supersampled)
  std::vector<unsigned char> buffer;
  Vec3 last_target = Vec3::Zero();
  std::vector<Color> foot_colors;

  Impl(const robot::Robot& r, const terrain::Terrain& t, const RenderOptions& o) : robot(r), course(t.course) {
    w = o.width * o.supersample;
    h = o.height * o.supersample;
    ctx = OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, nullptr);
    if (!ctx) throw Error("OSMesa: cannot create an OpenGL context (is Mesa's libosmesa6 installed?)");
    buffer.assign(static_cast<std::size_t>(w) * h * 4, 0);
    makeCurrent();

    const Color base = rgb(SceneRenderer::baseColor());
    const Color leg{0.22f, 0.22f, 0.25f}, foot{0.08f, 0.08f, 0.08f};
    std::vector<std::string> foot_links;
    for (const auto& f : r.config.feet) foot_links.push_back(f.frame);
    for (std::size_t b = 0; b < r.model.bodies.size(); ++b) {
      const auto& body = r.model.bodies[b];
      const auto& shapes = body.visuals.empty() ? body.collisions : body.visuals;
      Mesh m;
      for (const auto& s : shapes) {
        const bool is_foot = s.type == robot::ShapeType::Sphere &&
                             std::find(foot_links.begin(), foot_links.end(), s.source_link) != foot_links.end();
        addShape(m, s, b == 0 ? base : is_foot ? foot : leg);
      }
      bodies.push_back(std::move(m));
    }
    for (const auto& f : r.config.feet) foot_colors.push_back(rgb(footColor(f.name)));

    glEnableClientState(GL_VERTEX_ARRAY);
    glEnableClientState(GL_NORMAL_ARRAY);
    glEnableClientState(GL_COLOR_ARRAY);
    // Static triangles are compiled once; Mesa keeps display lists in its own buffers.
    const Mesh tm = terrainMesh(t.geometry);
    terrain_list = glGenLists(1);
    glNewList(terrain_list, GL_COMPILE);
    drawMesh(tm);
    glEndList();
    for (const Mesh& m : bodies) {
      const GLuint l = glGenLists(1);
      glNewList(l, GL_COMPILE);
      drawMesh(m);
      glEndList();
      body_lists.push_back(l);
    }
  }

  ~Impl() {
    if (ctx) OSMesaDestroyContext(ctx);
  }

  void makeCurrent() {
    if (!OSMesaMakeCurrent(ctx, buffer.data(), GL_UNSIGNED_BYTE, w, h))
      throw Error(fmt::format("OSMesa: cannot draw into a {}x{} buffer", w, h));
  }

  /// The robot's pose between steps k and k + 1.
  struct Pose {
    Vec3 p_WB;
    Quat q_WB;
    VecX q;
    bool valid = false;
  };

  static Pose poseAt(const eval::TrialTrace& tr, std::size_t k, double t) {
    const auto& a = tr.steps[k];
    Pose p{a.p_WB, a.q_WB, a.q, true};
    if (k + 1 < tr.steps.size()) {
      const auto& b = tr.steps[k + 1];
      const double dt = b.time - a.time;
      const double s = dt > 0 ? std::clamp((t - a.time) / dt, 0.0, 1.0) : 0.0;
      if (s > 0 && b.p_WB.allFinite() && b.q.allFinite() && b.q.size() == a.q.size()) {
        p.p_WB = (1 - s) * a.p_WB + s * b.p_WB;
        p.q_WB = a.q_WB.slerp(s, b.q_WB);
        p.q = (1 - s) * a.q + s * b.q;
      }
    }
    p.valid = p.p_WB.allFinite() && p.q.allFinite() && p.q_WB.coeffs().allFinite();
    return p;
  }

  cv::Mat draw(const eval::TrialTrace& tr, double t, const RenderOptions& o) {
    makeCurrent();
    const auto it = std::upper_bound(tr.steps.begin(), tr.steps.end(), t,
                                     [](double v, const eval::TraceStep& s) { return v < s.time; });
    const std::size_t k = it == tr.steps.begin() ? 0 : static_cast<std::size_t>(it - tr.steps.begin()) - 1;
    const eval::TraceStep& st = tr.steps[k];
    Pose pose = poseAt(tr, k, t);
    pose.valid = pose.valid && pose.q.size() == static_cast<Eigen::Index>(robot.config.joint_order.size());

    glViewport(0, 0, w, h);
    glClearColor(0.80f, 0.86f, 0.93f, 1.f);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glEnable(GL_DEPTH_TEST);
    glEnable(GL_NORMALIZE);
    glShadeModel(GL_SMOOTH);

    const double hd = course.heading;
    const Vec3 fwd(std::cos(hd), std::sin(hd), 0), left(-std::sin(hd), std::cos(hd), 0);
    if (pose.valid) last_target = pose.p_WB;
    const Vec3 target = last_target;
    Vec3 eye = target + Vec3(0, 0, 1), up = Vec3::UnitZ();
    switch (o.camera) {
      case Camera::Side: eye = target - 3.2 * left + Vec3(0, 0, 0.7); break;
      case Camera::Follow: eye = target - 2.6 * fwd - 0.9 * left + Vec3(0, 0, 1.4); break;
      case Camera::Top:
        eye = target + Vec3(0, 0, 4.5);
        up = left;
        break;
    }
    glMatrixMode(GL_PROJECTION);
    const Mat4 P = perspective(40.0 * M_PI / 180.0, double(w) / h, 0.05, 80.0);
    glLoadMatrixd(P.data());
    glMatrixMode(GL_MODELVIEW);
    const Mat4 V = lookAt(eye, target, up);
    glLoadMatrixd(V.data());

    glEnable(GL_LIGHTING);
    glEnable(GL_COLOR_MATERIAL);
    glColorMaterial(GL_FRONT_AND_BACK, GL_AMBIENT_AND_DIFFUSE);
    glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, GL_TRUE);
    const GLfloat sun[] = {0.35f, -0.55f, 1.0f, 0.f}, sun_d[] = {0.75f, 0.75f, 0.72f, 1.f};
    const GLfloat fill[] = {-0.6f, 0.5f, 0.4f, 0.f}, fill_d[] = {0.25f, 0.25f, 0.3f, 1.f};
    const GLfloat amb[] = {0.35f, 0.35f, 0.35f, 1.f}, none[] = {0.f, 0.f, 0.f, 1.f};
    glLightModelfv(GL_LIGHT_MODEL_AMBIENT, amb);
    glEnable(GL_LIGHT0);
    glLightfv(GL_LIGHT0, GL_POSITION, sun);
    glLightfv(GL_LIGHT0, GL_DIFFUSE, sun_d);
    glLightfv(GL_LIGHT0, GL_AMBIENT, none);
    glEnable(GL_LIGHT1);
    glLightfv(GL_LIGHT1, GL_POSITION, fill);
    glLightfv(GL_LIGHT1, GL_DIFFUSE, fill_d);
    glLightfv(GL_LIGHT1, GL_AMBIENT, none);

    glCallList(terrain_list);

    if (pose.valid) {
      const VecX q_body = robot::policyToBodyOrder(robot, pose.q);
      const std::vector<Iso3> T_BBi = robot::bodyPosesInBase(robot.model, q_body);
      Iso3 T_WB = Iso3::Identity();
      T_WB.translation() = pose.p_WB;
      T_WB.linear() = pose.q_WB.normalized().toRotationMatrix();
      for (std::size_t b = 0; b < body_lists.size(); ++b) {
        const Mat4 M = (T_WB * T_BBi[b]).matrix();
        glPushMatrix();
        glMultMatrixd(M.data());
        glCallList(body_lists[b]);
        glPopMatrix();
      }
    }

    // Markers: feet in contact as green balls around the foot, targets as rings in the foot's colour.
    Mesh marks;
    for (std::size_t i = 0; i < st.feet.size(); ++i) {
      const auto& f = st.feet[i];
      const Color c = i < foot_colors.size() ? foot_colors[i] : Color{1, 0, 1};
      if (f.contact && f.p_W.allFinite()) addSphere(marks, f.p_W, 0.042, {0.1f, 0.85f, 0.2f}, 12);
      if (f.target_W.allFinite())
        addRing(marks, f.target_W + Vec3(0, 0, 0.006), f.satisfied ? 0.035 : 0.055, 0.075, c);
    }
    glDisable(GL_LIGHTING);
    glEnable(GL_POLYGON_OFFSET_FILL);
    glPolygonOffset(-1.f, -2.f);
    drawMesh(marks);
    glDisable(GL_POLYGON_OFFSET_FILL);
    glFinish();
    if (const GLenum e = glGetError(); e != GL_NO_ERROR) throw Error(fmt::format("OpenGL error 0x{:x} while drawing", e));

    // OSMesa's rows run bottom-up.
    cv::Mat rgba(h, w, CV_8UC4, buffer.data()), bgr;
    cv::cvtColor(rgba, bgr, cv::COLOR_RGBA2BGR);
    cv::flip(bgr, bgr, 0);
    if (o.supersample > 1) cv::resize(bgr, bgr, cv::Size(o.width, o.height), 0, 0, cv::INTER_AREA);
    return bgr;
  }
};

SceneRenderer::SceneRenderer(const robot::Robot& robot, const terrain::Terrain& terrain, const RenderOptions& options)
    : options_(options) {
  validate(options_);
  impl_ = std::make_unique<Impl>(robot, terrain, options_);
}

SceneRenderer::~SceneRenderer() = default;

namespace {

void overlay(cv::Mat& img, const eval::TrialTrace& tr, const eval::TraceStep& st, double t, bool ended) {
  const double scale = std::max(0.35, img.rows / 800.0);
  const int th = 1, lh = static_cast<int>(std::lround(26 * scale / 0.45));
  const auto font = cv::FONT_HERSHEY_SIMPLEX;
  cv::Mat band = img(cv::Rect(0, 0, img.cols, std::min(img.rows, 3 * lh + lh / 3)));
  band *= 0.45;
  const cv::Scalar white(255, 255, 255);
  const bool ok = tr.result.success;
  const cv::Scalar outcome_col = ok ? cv::Scalar(80, 230, 80) : cv::Scalar(80, 80, 255);
  cv::putText(img, fmt::format("{}  {}  {}", tr.suite, tr.key.str(), tr.policy), cv::Point(8, lh), font, scale, white,
              th, cv::LINE_AA);
  std::string line = fmt::format("t {:5.2f} s   distance {:5.2f} m", t, st.progress);
  if (st.stage >= 0) line += fmt::format("   stage {}", st.stage);
  cv::putText(img, line, cv::Point(8, 2 * lh), font, scale, white, th, cv::LINE_AA);
  // The outcome appears when it happens (the trial's last step), not as a spoiler from the first frame.
  if (!ended) return;
  const std::string out = fmt::format("{} at {:.2f} s, {:.2f} m", eval::outcomeName(tr.result.outcome),
                                      tr.result.time, tr.result.distance);
  cv::putText(img, out, cv::Point(8, 3 * lh), font, scale, outcome_col, 2, cv::LINE_AA);
}

}  // namespace

terrain::RgbImage SceneRenderer::renderAt(const eval::TrialTrace& tr, double t) {
  if (tr.steps.empty()) throw Error("render: the trace has no steps");
  const double end = tr.steps.back().time;
  const double tc = std::clamp(t, 0.0, end);
  cv::Mat img = impl_->draw(tr, tc, options_);
  if (options_.overlay) {
    const auto it = std::upper_bound(tr.steps.begin(), tr.steps.end(), tc,
                                     [](double v, const eval::TraceStep& s) { return v < s.time; });
    const auto& st = it == tr.steps.begin() ? tr.steps.front() : *(it - 1);
    overlay(img, tr, st, tc, t >= end - 1e-9);
  }
  terrain::RgbImage out;
  out.width = img.cols;
  out.height = img.rows;
  out.pixels.resize(static_cast<std::size_t>(img.cols) * img.rows * 3);
  cv::Mat view(img.rows, img.cols, CV_8UC3, out.pixels.data());
  cv::cvtColor(img, view, cv::COLOR_BGR2RGB);
  return out;
}

terrain::RgbImage SceneRenderer::renderFrame(const eval::TrialTrace& tr, int index) {
  return renderAt(tr, index / options_.fps);
}

}  // namespace gecco::render
