#include "app/world_preview.hpp"

#include <GL/gl.h>
#include <GL/osmesa.h>
#include <png.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>

#include "sim/error.hpp"
#include "worlds/mesh_builder.hpp"

namespace raydar {

void write_png_rgb(const std::string& path, int width, int height, const std::vector<unsigned char>& rgb) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) throw DataError(path + ": cannot open for writing");
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    std::fclose(f);
    throw DataError(path + ": PNG encoding failed");
  }
  png_init_io(png, f);
  png_set_IHDR(png, info, static_cast<png_uint_32>(width), static_cast<png_uint_32>(height), 8, PNG_COLOR_TYPE_RGB,
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (int y = 0; y < height; ++y)
    png_write_row(png, const_cast<png_bytep>(rgb.data() + static_cast<std::size_t>(y) * width * 3));
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  if (std::fclose(f) != 0) throw DataError(path + ": write failed");
}

namespace {

using Mat4 = Eigen::Matrix4d;

Mat4 ortho(double l, double r, double b, double t, double n, double f) {
  Mat4 m = Mat4::Identity();
  m(0, 0) = 2 / (r - l);
  m(1, 1) = 2 / (t - b);
  m(2, 2) = -2 / (f - n);
  m(0, 3) = -(r + l) / (r - l);
  m(1, 3) = -(t + b) / (t - b);
  m(2, 3) = -(f + n) / (f - n);
  return m;
}

Mat4 perspective(double fovy_rad, double aspect, double n, double f) {
  const double c = 1.0 / std::tan(0.5 * fovy_rad);
  Mat4 m = Mat4::Zero();
  m(0, 0) = c / aspect;
  m(1, 1) = c;
  m(2, 2) = (f + n) / (n - f);
  m(2, 3) = 2 * f * n / (n - f);
  m(3, 2) = -1;
  return m;
}

Mat4 look_at(const Vec3& eye, const Vec3& target, const Vec3& up) {
  const Vec3 fwd = (target - eye).normalized();
  const Vec3 side = fwd.cross(up).normalized();
  const Vec3 u = side.cross(fwd);
  Mat4 m = Mat4::Identity();
  m.block<1, 3>(0, 0) = side.transpose();
  m.block<1, 3>(1, 0) = u.transpose();
  m.block<1, 3>(2, 0) = -fwd.transpose();
  m(0, 3) = -side.dot(eye);
  m(1, 3) = -u.dot(eye);
  m(2, 3) = fwd.dot(eye);
  return m;
}

// An OSMesa context with its own colour buffer; released on destruction.
class Canvas {
 public:
  Canvas(int w, int h) : w_(w), h_(h), buf_(static_cast<std::size_t>(w) * h * 4) {
    const int attribs[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 24, OSMESA_STENCIL_BITS, 0, OSMESA_ACCUM_BITS, 0,
                           OSMESA_PROFILE, OSMESA_COMPAT_PROFILE, 0};
    ctx_ = OSMesaCreateContextAttribs(attribs, nullptr);
    if (!ctx_) ctx_ = OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, nullptr);
    if (!ctx_) throw DataError("preview: OSMesa context creation failed");
    if (!OSMesaMakeCurrent(ctx_, buf_.data(), GL_UNSIGNED_BYTE, w, h)) {
      OSMesaDestroyContext(ctx_);
      throw DataError("preview: OSMesaMakeCurrent failed");
    }
  }
  ~Canvas() { OSMesaDestroyContext(ctx_); }
  Canvas(const Canvas&) = delete;
  Canvas& operator=(const Canvas&) = delete;

  // RGB rows top to bottom (OSMesa's buffer is bottom-up).
  std::vector<unsigned char> rgb() {
    glFinish();
    std::vector<unsigned char> out(static_cast<std::size_t>(w_) * h_ * 3);
    for (int y = 0; y < h_; ++y)
      for (int x = 0; x < w_; ++x)
        for (int c = 0; c < 3; ++c)
          out[(static_cast<std::size_t>(y) * w_ + x) * 3 + c] = buf_[(static_cast<std::size_t>(h_ - 1 - y) * w_ + x) * 4 + c];
    return out;
  }

 private:
  int w_, h_;
  std::vector<unsigned char> buf_;
  OSMesaContext ctx_ = nullptr;
};

void load(GLenum mode, const Mat4& m) {
  glMatrixMode(mode);
  const Eigen::Matrix4d cm = m;  // Eigen is column-major, as OpenGL expects
  glLoadMatrixd(cm.data());
}

// Flat-shaded triangles as vertex arrays; `shade(n, centroid)` gives the light factor.
template <class Shade>
void draw_mesh(const World& w, const TriangleMesh& mesh, const Iso3& T, Shade shade) {
  const std::size_t n = mesh.triangle_count();
  std::vector<float> pos(9 * n);
  std::vector<unsigned char> col(12 * n);
  for (std::size_t t = 0; t < n; ++t) {
    Vec3 v[3];
    for (int k = 0; k < 3; ++k) v[k] = T * triangle_vertex(mesh, t, k);
    const Vec3 nrm = (v[1] - v[0]).cross(v[2] - v[0]).normalized();
    const double s = std::clamp(shade(nrm, (v[0] + v[1] + v[2]) / 3.0), 0.0, 1.0);
    const std::uint16_t m = mesh.material[t];
    const float* rgb = m < w.materials.size() ? w.materials[m].rgb : w.materials.front().rgb;
    for (int k = 0; k < 3; ++k) {
      for (int c = 0; c < 3; ++c) {
        pos[9 * t + 3 * k + c] = static_cast<float>(v[k][c]);
        col[12 * t + 4 * k + c] = static_cast<unsigned char>(std::lround(255.0 * std::clamp(rgb[c] * s, 0.0, 1.0)));
      }
      col[12 * t + 4 * k + 3] = 255;
    }
  }
  glEnableClientState(GL_VERTEX_ARRAY);
  glEnableClientState(GL_COLOR_ARRAY);
  glVertexPointer(3, GL_FLOAT, 0, pos.data());
  glColorPointer(4, GL_UNSIGNED_BYTE, 0, col.data());
  glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(3 * n));
  glDisableClientState(GL_COLOR_ARRAY);
  glDisableClientState(GL_VERTEX_ARRAY);
}

void draw_actors(const World& w, const std::function<double(const Vec3&, const Vec3&)>& shade) {
  for (const Actor& a : w.actors) {
    if (a.trajectory.empty()) continue;
    draw_mesh(w, a.mesh, a.trajectory.pose(a.trajectory.t_begin()).T_W_B(), shade);
  }
}

bool outdoor(const World& w) { return w.kind == "forest" || w.kind == "carpark"; }

}  // namespace

void render_top_png(const World& w, const std::string& path, const PreviewOptions& opt) {
  if (w.mesh.triangle_count() == 0) throw DataError("preview: empty mesh");
  Vec3 lo, hi;
  mesh_bounds(w.mesh, lo, hi);
  for (const RoutePoint& p : w.route.points) {
    lo = lo.cwiseMin(p.p_W);
    hi = hi.cwiseMax(p.p_W);
  }
  const double aspect = static_cast<double>(opt.width_px) / opt.height_px;
  Vec3 c = 0.5 * (lo + hi);
  double half_w = 0.52 * (hi.x() - lo.x()), half_h = 0.52 * (hi.y() - lo.y());
  if (half_w / half_h > aspect) half_h = half_w / aspect; else half_w = half_h * aspect;
  Canvas canvas(opt.width_px, opt.height_px);
  glViewport(0, 0, opt.width_px, opt.height_px);
  glClearColor(outdoor(w) ? 0.85f : 0.08f, outdoor(w) ? 0.88f : 0.08f, outdoor(w) ? 0.90f : 0.10f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  glEnable(GL_CULL_FACE);
  glCullFace(GL_BACK);
  glFrontFace(GL_CCW);
  // The view transform puts the map centre on the axis, so the box is symmetric about it.
  load(GL_PROJECTION, ortho(-half_w, half_w, -half_h, half_h, 1.0, (hi.z() - lo.z()) + 200.0));
  load(GL_MODELVIEW, look_at(Vec3(c.x(), c.y(), hi.z() + 100.0), Vec3(c.x(), c.y(), lo.z()), Vec3::UnitY()));
  const Vec3 light = Vec3(0.35, 0.45, 0.82).normalized();
  const double zspan = std::max(1.0, hi.z() - lo.z());
  auto shade = [&](const Vec3& n, const Vec3& centroid) {
    // Diffuse sun plus a height cue (higher = brighter), so levels read apart.
    return (0.35 + 0.65 * std::max(0.0, n.dot(light))) * (0.75 + 0.35 * (centroid.z() - lo.z()) / zspan);
  };
  draw_mesh(w, w.mesh, Iso3::Identity(), shade);
  draw_actors(w, shade);
  // The route on top: a red line, the start as a green dot.
  glDisable(GL_DEPTH_TEST);
  glLineWidth(std::max(2.0f, opt.width_px / 500.0f));
  glColor3f(0.95f, 0.1f, 0.1f);
  glBegin(GL_LINE_STRIP);
  for (const RoutePoint& p : w.route.points) glVertex3d(p.p_W.x(), p.p_W.y(), p.p_W.z() + 1.0);
  glEnd();
  if (!w.route.points.empty()) {
    glPointSize(std::max(8.0f, opt.width_px / 100.0f));
    glColor3f(0.1f, 0.9f, 0.2f);
    glBegin(GL_POINTS);
    const Vec3& s = w.route.points.front().p_W;
    glVertex3d(s.x(), s.y(), s.z() + 1.0);
    glEnd();
  }
  const GLenum err = glGetError();
  if (err != GL_NO_ERROR) throw DataError("preview: OpenGL error " + std::to_string(err));
  write_png_rgb(path, opt.width_px, opt.height_px, canvas.rgb());
}

void render_start_png(const World& w, const std::string& path, const PreviewOptions& opt) {
  if (w.route.points.size() < 2) throw DataError("preview: the route has fewer than two points");
  const Vec3 start = w.route.points.front().p_W;
  Vec3 ahead = w.route.points.back().p_W;
  double s = 0.0;
  for (std::size_t i = 1; i < w.route.points.size(); ++i) {
    s += (w.route.points[i].p_W - w.route.points[i - 1].p_W).norm();
    if (s >= opt.look_ahead_m) {
      ahead = w.route.points[i].p_W;
      break;
    }
  }
  const Vec3 eye = start + Vec3(0, 0, opt.eye_height_m);
  const Vec3 target = ahead + Vec3(0, 0, opt.eye_height_m * 0.8);
  Canvas canvas(opt.width_px, opt.height_px);
  glViewport(0, 0, opt.width_px, opt.height_px);
  const bool out = outdoor(w);
  const float sky[3] = {0.62f, 0.76f, 0.92f}, dark[3] = {0.0f, 0.0f, 0.0f};
  const float* bg = out ? sky : dark;
  glClearColor(bg[0], bg[1], bg[2], 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  glEnable(GL_CULL_FACE);
  glCullFace(GL_BACK);
  load(GL_PROJECTION, perspective(opt.fov_deg * M_PI / 180.0, static_cast<double>(opt.width_px) / opt.height_px, 0.1, 2000.0));
  load(GL_MODELVIEW, look_at(eye, target, Vec3::UnitZ()));
  const Vec3 sun = Vec3(0.35, 0.45, 0.82).normalized();
  auto shade = [&](const Vec3& n, const Vec3& centroid) {
    if (out) return 0.45 + 0.55 * std::max(0.0, n.dot(sun));
    // Underground: a headlamp at the eye, falling off with distance.
    const Vec3 d = eye - centroid;
    const double r = d.norm();
    return (0.15 + 0.85 * std::max(0.0, n.dot(d / r))) * std::min(1.0, 12.0 / (r + 2.0)) * 1.4;
  };
  draw_mesh(w, w.mesh, Iso3::Identity(), shade);
  draw_actors(w, shade);
  const GLenum err = glGetError();
  if (err != GL_NO_ERROR) throw DataError("preview: OpenGL error " + std::to_string(err));
  write_png_rgb(path, opt.width_px, opt.height_px, canvas.rgb());
}

}  // namespace raydar
