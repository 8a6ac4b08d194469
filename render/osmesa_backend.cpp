// The OSMesa renderer, the one part of render/ that links libOSMesa (and through it LLVM, whose
// loading costs a process 20-30 ms): built as a module of its own that Renderer loads on its
// first Render (render/renderer.cpp), so a run that takes no snapshot never loads it.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <utility>
#include <vector>

#include "render/render_backend.hpp"

// OpenGL comes from libOSMesa alone: it exports every GL entry point, so nothing goes through
// libGL's dispatcher (which has no context here)
#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <GL/glext.h>
#include <GL/osmesa.h>

#include "render/polygon.hpp"

namespace twistbench::render {

namespace {

constexpr double kPi = std::numbers::pi;

float F(double x) { return static_cast<float>(x); }

void Colour(const Rgba& c) { glColor4f(c.r, c.g, c.b, c.a); }

void Vertex(const Eigen::Vector3d& p) { glVertex3d(p.x(), p.y(), p.z()); }

void Normal(const Eigen::Vector3d& n) { glNormal3d(n.x(), n.y(), n.z()); }

// a round number of metres near `x`: 1, 2 or 5 times a power of ten
double RoundLength(double x) {
  if (!(x > 0.0)) return 1.0;
  const double p = std::pow(10.0, std::floor(std::log10(x)));
  const double m = x / p;
  return (m < 1.5 ? 1.0 : m < 3.5 ? 2.0 : m < 7.5 ? 5.0 : 10.0) * p;
}

// ---- a small stroke font for the scale bar's label: digits, '.', '-', 'm', ' ' ----
// glyph cells are 3 wide and 6 tall, y down; segments as (x0, y0, x1, y1)
using Stroke = std::array<float, 4>;
constexpr float kGlyphAdvance = 4.5f;

std::vector<Stroke> Glyph(char c) {
  // seven segments: a top, b upper right, c lower right, d bottom, e lower left, f upper left,
  // g middle
  static constexpr Stroke kSeg[7] = {{0, 0, 3, 0}, {3, 0, 3, 3}, {3, 3, 3, 6}, {0, 6, 3, 6},
                                     {0, 3, 0, 6}, {0, 0, 0, 3}, {0, 3, 3, 3}};
  static constexpr const char* kDigits[10] = {"abcdef", "bc",     "abdeg", "abcdg",   "bcfg",
                                              "acdfg",  "acdefg", "abc",   "abcdefg", "abcdfg"};
  std::vector<Stroke> out;
  if (c >= '0' && c <= '9') {
    for (const char* s = kDigits[c - '0']; *s != '\0'; ++s) out.push_back(kSeg[*s - 'a']);
  } else if (c == '.') {
    out.push_back({1.2f, 5.4f, 1.2f, 6.0f});
  } else if (c == '-') {
    out.push_back(kSeg[6]);
  } else if (c == 'm') {
    out = {{0, 3, 0, 6}, {0, 3, 3, 3}, {1.5f, 3, 1.5f, 6}, {3, 3, 3, 6}};
  }
  return out;
}

// draws `text` with its top-left corner at pixel (x, y), glyphs `height` pixels tall
void DrawText(const std::string& text, double x, double y, double height) {
  const double s = height / 6.0;
  glBegin(GL_LINES);
  double pen = x;
  for (char c : text) {
    for (const Stroke& k : Glyph(c)) {
      glVertex2d(pen + s * k[0], y + s * k[1]);
      glVertex2d(pen + s * k[2], y + s * k[3]);
    }
    pen += s * kGlyphAdvance;
  }
  glEnd();
}

double TextWidth(const std::string& text, double height) {
  return text.empty()
             ? 0.0
             : (height / 6.0) * (kGlyphAdvance * static_cast<double>(text.size() - 1) + 3.0);
}

std::string LengthLabel(double metres) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%g m", metres);
  return buf;
}

// ---- solids for obstacles and arrows, in immediate mode ----

void DrawBox(const Obstacle& o) {
  const double c = std::cos(o.yaw_rad), s = std::sin(o.yaw_rad);
  const Eigen::Vector3d ex(c, s, 0), ey(-s, c, 0), ez(0, 0, 1);
  const Eigen::Vector3d centre(o.centre_m.x(), o.centre_m.y(), 0.5 * o.size_m.z());
  const Eigen::Vector3d h = 0.5 * o.size_m;
  const Eigen::Vector3d axes[3] = {ex, ey, ez};
  Colour(o.colour);
  glBegin(GL_QUADS);
  for (int a = 0; a < 3; ++a) {
    const Eigen::Vector3d& n = axes[a];
    const Eigen::Vector3d& u = axes[(a + 1) % 3];
    const Eigen::Vector3d& v = axes[(a + 2) % 3];
    const double hn = h[a], hu = h[(a + 1) % 3], hv = h[(a + 2) % 3];
    for (double side : {1.0, -1.0}) {
      const Eigen::Vector3d f = centre + side * hn * n;
      Normal(side * n);
      // counter-clockwise seen from outside
      Vertex(f - side * hu * u - hv * v);
      Vertex(f + side * hu * u - hv * v);
      Vertex(f + side * hu * u + hv * v);
      Vertex(f - side * hu * u + hv * v);
    }
  }
  glEnd();
}

void DrawArrow(const Arrow& a) {
  if (!(a.direction.norm() > 0.0) || !(a.length_m > 0.0)) return;
  constexpr int kSides = 16;
  const Eigen::Vector3d d = a.direction.normalized();
  // an orthonormal frame around the arrow's axis
  const Eigen::Vector3d helper =
      std::abs(d.z()) < 0.9 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitX();
  const Eigen::Vector3d u = d.cross(helper).normalized();
  const Eigen::Vector3d v = d.cross(u);
  const double r = std::max(a.shaft_radius_m, 1e-4);
  const double head_length = std::min(0.35 * a.length_m, 8.0 * r);
  const double head_radius = 2.5 * r;
  const Eigen::Vector3d neck = a.origin_m + (a.length_m - head_length) * d;
  const Eigen::Vector3d tip = a.origin_m + a.length_m * d;
  auto radial = [&](int k) {
    const double t = 2.0 * kPi * k / kSides;
    return Eigen::Vector3d(std::cos(t) * u + std::sin(t) * v);
  };
  Colour(a.colour);
  // shaft
  glBegin(GL_QUAD_STRIP);
  for (int k = 0; k <= kSides; ++k) {
    const Eigen::Vector3d n = radial(k);
    Normal(n);
    Vertex(a.origin_m + r * n);
    Vertex(neck + r * n);
  }
  glEnd();
  // head: a cone and its base
  const double slope = head_radius / head_length;
  glBegin(GL_TRIANGLES);
  for (int k = 0; k < kSides; ++k) {
    const Eigen::Vector3d n0 = radial(k), n1 = radial(k + 1);
    Normal((n0 + slope * d).normalized());
    Vertex(neck + head_radius * n0);
    Normal((n1 + slope * d).normalized());
    Vertex(neck + head_radius * n1);
    Normal(((n0 + n1).normalized() + slope * d).normalized());
    Vertex(tip);
    Normal(-d);
    Vertex(neck + head_radius * n1);
    Vertex(neck + head_radius * n0);
    Vertex(neck);
  }
  glEnd();
}

// ---- the ground's extent ----

Eigen::AlignedBox2d GroundBounds(const Scene& scene) {
  const Ground& g = scene.ground;
  Eigen::AlignedBox2d box = ContentBounds(scene);
  if (g.half_extent_m > 0.0) {
    const Eigen::Vector2d c =
        box.isEmpty() ? Eigen::Vector2d(0.0, 0.0) : Eigen::Vector2d(box.center());
    const Eigen::Vector2d h(g.half_extent_m, g.half_extent_m);
    return Eigen::AlignedBox2d(c - h, c + h);
  }
  box.extend(scene.camera.target_m.head<2>());
  box.extend(scene.camera.eye_m.head<2>());
  const Eigen::Vector2d grow(10.0, 10.0);
  return Eigen::AlignedBox2d(box.min() - grow, box.max() + grow);
}

// a mesh part's colour as drawn: a ghost's is mixed with its tint
Rgba PartColour(const MeshPart& part, const RobotInstance& robot) {
  if (!robot.ghost) return part.diffuse;
  const float w = std::clamp(robot.ghost_tint_weight, 0.0f, 1.0f);
  const Rgba& t = robot.ghost_tint;
  return {(1 - w) * part.diffuse.r + w * t.r, (1 - w) * part.diffuse.g + w * t.g,
          (1 - w) * part.diffuse.b + w * t.b, std::clamp(robot.ghost_opacity, 0.0f, 1.0f)};
}

void DrawMesh(const Mesh& mesh, const RobotInstance& robot, bool colour) {
  glPushMatrix();
  glTranslated(robot.pose.x_m, robot.pose.y_m, 0.0);
  glRotated(robot.pose.theta_rad * 180.0 / kPi, 0.0, 0.0, 1.0);
  for (const MeshPart& part : mesh.parts) {
    if (colour) {
      Colour(PartColour(part, robot));
      const GLfloat spec[4] = {part.specular.r, part.specular.g, part.specular.b, 1.0f};
      glMaterialfv(GL_FRONT_AND_BACK, GL_SPECULAR, spec);
      glMaterialf(GL_FRONT_AND_BACK, GL_SHININESS, part.shininess);
    }
    glVertexPointer(3, GL_FLOAT, 0, part.positions.data());
    glNormalPointer(GL_FLOAT, 0, part.normals.data());
    glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(part.positions.size() / 3));
  }
  glPopMatrix();
}

// ---- the OSMesa context and its framebuffers ----

struct Context {
  OSMesaContext osmesa = nullptr;
  // OSMesa needs a buffer of its own; everything is drawn into the framebuffer objects below
  std::array<std::uint8_t, 4 * 4 * 4> dummy{};
  GLint max_samples = 0;
  GLint max_size = 0;
  std::string description;
  // the multisampled target (when multisampling) and the single-sample one read back
  GLuint ms_fbo = 0, ms_colour = 0, ms_depth = 0;
  GLuint fbo = 0, colour = 0, depth = 0;
  int width = 0, height = 0, samples = 0;

  ~Context() {
    if (osmesa == nullptr) return;
    MakeCurrent();
    FreeFramebuffers();
    OSMesaDestroyContext(osmesa);
  }

  bool MakeCurrent() {
    return OSMesaMakeCurrent(osmesa, dummy.data(), GL_UNSIGNED_BYTE, 4, 4) == GL_TRUE;
  }

  void FreeFramebuffers() {
    const GLuint fbos[2] = {ms_fbo, fbo};
    const GLuint rbs[4] = {ms_colour, ms_depth, colour, depth};
    glDeleteFramebuffers(2, fbos);
    glDeleteRenderbuffers(4, rbs);
    ms_fbo = ms_colour = ms_depth = fbo = colour = depth = 0;
    width = height = samples = 0;
  }

  // (re)makes the framebuffers for w x h pixels at `n` samples (1: no multisampling)
  std::string Framebuffers(int w, int h, int n) {
    if (w == width && h == height && n == samples) return {};
    FreeFramebuffers();
    auto make = [&](GLuint* fb, GLuint* c, GLuint* d, int s) -> bool {
      glGenFramebuffers(1, fb);
      glGenRenderbuffers(1, c);
      glGenRenderbuffers(1, d);
      glBindFramebuffer(GL_FRAMEBUFFER, *fb);
      glBindRenderbuffer(GL_RENDERBUFFER, *c);
      glRenderbufferStorageMultisample(GL_RENDERBUFFER, s > 1 ? s : 0, GL_RGBA8, w, h);
      glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, *c);
      glBindRenderbuffer(GL_RENDERBUFFER, *d);
      glRenderbufferStorageMultisample(GL_RENDERBUFFER, s > 1 ? s : 0, GL_DEPTH24_STENCIL8, w, h);
      glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_STENCIL_ATTACHMENT, GL_RENDERBUFFER, *d);
      return glCheckFramebufferStatus(GL_FRAMEBUFFER) == GL_FRAMEBUFFER_COMPLETE;
    };
    if (n > 1 && !make(&ms_fbo, &ms_colour, &ms_depth, n)) {
      FreeFramebuffers();
      return "render: cannot make a " + std::to_string(n) + "x multisampled framebuffer";
    }
    if (!make(&fbo, &colour, &depth, 1)) {
      FreeFramebuffers();
      return "render: cannot make a " + std::to_string(w) + "x" + std::to_string(h) +
             " framebuffer";
    }
    width = w;
    height = h;
    samples = n;
    return {};
  }
};

// what one frame is drawn with
struct FrameSetup {
  int width = 0;  // of the framebuffer, pixels
  int height = 0;
  double px = 1.0;    // framebuffer pixels per output pixel (the supersampling factor)
  int out_width = 0;  // of the output image
  int out_height = 0;
};

void DrawFlatLayers(const Scene& scene, const FrameSetup& f) {
  const Ground& g = scene.ground;
  glDisable(GL_LIGHTING);
  glDisable(GL_DEPTH_TEST);
  glEnable(GL_BLEND);
  glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);

  // the ground
  const Eigen::AlignedBox2d ground = GroundBounds(scene);
  if (g.visible) {
    Colour(g.colour);
    glBegin(GL_QUADS);
    glVertex2d(ground.min().x(), ground.min().y());
    glVertex2d(ground.max().x(), ground.min().y());
    glVertex2d(ground.max().x(), ground.max().y());
    glVertex2d(ground.min().x(), ground.max().y());
    glEnd();
  }

  // regions, triangulated
  for (const Region& r : scene.regions) {
    Colour(r.colour);
    glBegin(GL_TRIANGLES);
    for (const auto& t : TriangulatePolygon(r.polygon_m)) {
      for (int i : t) {
        const Eigen::Vector2d& p = r.polygon_m[static_cast<std::size_t>(i)];
        glVertex2d(p.x(), p.y());
      }
    }
    glEnd();
  }

  // the metric grid, aligned with W's origin; minor lines first, then major ones over them
  if (g.visible && g.grid_spacing_m > 0.0) {
    const double s = g.grid_spacing_m;
    const long i0 = static_cast<long>(std::ceil(ground.min().x() / s));
    const long i1 = static_cast<long>(std::floor(ground.max().x() / s));
    const long j0 = static_cast<long>(std::ceil(ground.min().y() / s));
    const long j1 = static_cast<long>(std::floor(ground.max().y() / s));
    const long major = std::max(g.major_every, 1);
    // too many minor lines would be a grey blur: keep the major ones only
    const bool minor = (i1 - i0) + (j1 - j0) < 4000;
    for (int pass = 0; pass < 2; ++pass) {
      const bool majors = pass == 1;
      if (!majors && !minor) continue;
      Colour(majors ? g.major_grid_colour : g.grid_colour);
      glLineWidth(F((majors ? 1.6 : 1.0) * f.px));
      glBegin(GL_LINES);
      for (long i = i0; i <= i1; ++i) {
        if ((i % major == 0) != majors) continue;
        const double x = static_cast<double>(i) * s;
        glVertex2d(x, ground.min().y());
        glVertex2d(x, ground.max().y());
      }
      for (long j = j0; j <= j1; ++j) {
        if ((j % major == 0) != majors) continue;
        const double y = static_cast<double>(j) * s;
        glVertex2d(ground.min().x(), y);
        glVertex2d(ground.max().x(), y);
      }
      glEnd();
    }
  }

  // the paths
  for (const Polyline& line : scene.polylines) {
    if (line.points_m.size() < 2) continue;
    Colour(line.colour);
    glLineWidth(F(std::max(line.width_px, 0.1f) * f.px));
    if (line.dashed) {
      glEnable(GL_LINE_STIPPLE);
      glLineStipple(static_cast<GLint>(std::max(
                        1.0, std::round(2.0 * f.px * std::max(1.0f, 0.5f * line.width_px)))),
                    0x0FFF);
    }
    glBegin(GL_LINE_STRIP);
    for (const Eigen::Vector2d& p : line.points_m) glVertex2d(p.x(), p.y());
    glEnd();
    // round the joins of wide lines
    if (line.width_px * f.px > 3.0) {
      glPointSize(F(line.width_px * f.px));
      glEnable(GL_POINT_SMOOTH);
      if (!line.dashed) {
        glBegin(GL_POINTS);
        for (const Eigen::Vector2d& p : line.points_m) glVertex2d(p.x(), p.y());
        glEnd();
      }
      glDisable(GL_POINT_SMOOTH);
    }
    glDisable(GL_LINE_STIPPLE);
  }
}

// the scale bar: a bar on the ground near the image's lower-left corner, its length in metres
// written above it (in screen space, drawn by DrawOverlay)
struct ScaleBar {
  bool visible = false;
  Eigen::Vector3d start, end;
  double length_m = 0.0;
};

ScaleBar PlaceScaleBar(const Scene& scene) {
  ScaleBar bar;
  const Ground& g = scene.ground;
  if (!g.visible || !g.scale_bar) return bar;
  const int w = scene.width_px, h = scene.height_px;
  const Eigen::Vector2d anchor_px(0.04 * w, h - 0.05 * h);
  const auto start = PixelToGround(scene.camera, w, h, anchor_px);
  const auto right = PixelToGround(scene.camera, w, h, anchor_px + Eigen::Vector2d(1.0, 0.0));
  if (!start || !right) return bar;
  const Eigen::Vector3d step = *right - *start;  // ground per pixel to the right
  if (step.norm() < 1e-12) return bar;
  bar.length_m =
      g.scale_bar_length_m > 0.0 ? g.scale_bar_length_m : RoundLength(step.norm() * w / 6.0);
  bar.start = *start;
  bar.end = *start + bar.length_m * step.normalized();
  bar.visible = true;
  return bar;
}

void DrawScaleBarOnGround(const Scene& scene, const ScaleBar& bar, const FrameSetup& f) {
  if (!bar.visible) return;
  // four segments, alternately dark and light, a few pixels thick
  const Eigen::Vector3d along = bar.end - bar.start;
  const Eigen::Vector3d across = Eigen::Vector3d::UnitZ().cross(along).normalized();
  const double mpp =
      along.norm() /
      std::max(1.0, (ProjectToPixel(scene.camera, scene.width_px, scene.height_px, bar.end) -
                     ProjectToPixel(scene.camera, scene.width_px, scene.height_px, bar.start))
                        .norm());
  const double thick = 5.0 * mpp;
  const Rgba dark = scene.ground.scale_bar_colour;
  const Rgba light{1.0f, 1.0f, 1.0f, 1.0f};
  glBegin(GL_QUADS);
  for (int k = 0; k < 4; ++k) {
    Colour(k % 2 == 0 ? dark : light);
    const Eigen::Vector3d a = bar.start + (k / 4.0) * along;
    const Eigen::Vector3d b = bar.start + ((k + 1) / 4.0) * along;
    Vertex(a);
    Vertex(b);
    Vertex(b + thick * across);
    Vertex(a + thick * across);
  }
  glEnd();
  // an outline, so the light segments show on a light ground
  Colour(dark);
  glLineWidth(F(f.px));
  glBegin(GL_LINE_LOOP);
  Vertex(bar.start);
  Vertex(bar.end);
  Vertex(bar.end + thick * across);
  Vertex(bar.start + thick * across);
  glEnd();
}

void SetUpLighting(const Lighting& l) {
  glEnable(GL_LIGHTING);
  glEnable(GL_LIGHT0);
  glEnable(GL_NORMALIZE);
  glShadeModel(GL_SMOOTH);
  glEnable(GL_COLOR_MATERIAL);
  glColorMaterial(GL_FRONT_AND_BACK, GL_AMBIENT_AND_DIFFUSE);
  const GLfloat ambient[4] = {l.ambient, l.ambient, l.ambient, 1.0f};
  const GLfloat zero[4] = {0.0f, 0.0f, 0.0f, 1.0f};
  const GLfloat diffuse[4] = {l.diffuse, l.diffuse, l.diffuse, 1.0f};
  const GLfloat specular[4] = {l.specular, l.specular, l.specular, 1.0f};
  glLightModelfv(GL_LIGHT_MODEL_AMBIENT, ambient);
  glLightfv(GL_LIGHT0, GL_AMBIENT, zero);
  glLightfv(GL_LIGHT0, GL_DIFFUSE, diffuse);
  glLightfv(GL_LIGHT0, GL_SPECULAR, specular);
  // a direction (w = 0), given while the modelview holds the view: fixed in W
  const Eigen::Vector3d d =
      l.towards_light.norm() > 0.0 ? l.towards_light.normalized() : Eigen::Vector3d::UnitZ();
  const GLfloat position[4] = {F(d.x()), F(d.y()), F(d.z()), 0.0f};
  glLightfv(GL_LIGHT0, GL_POSITION, position);
  // the headlight: a direction fixed in the eye frame
  const GLfloat head[4] = {l.headlight, l.headlight, l.headlight, 1.0f};
  const GLfloat towards_eye[4] = {0.0f, 0.0f, 1.0f, 0.0f};
  if (l.headlight > 0.0f) {
    glEnable(GL_LIGHT1);
    glPushMatrix();
    glLoadIdentity();
    glLightfv(GL_LIGHT1, GL_POSITION, towards_eye);
    glPopMatrix();
    glLightfv(GL_LIGHT1, GL_AMBIENT, zero);
    glLightfv(GL_LIGHT1, GL_DIFFUSE, head);
    glLightfv(GL_LIGHT1, GL_SPECULAR, zero);
  } else {
    glDisable(GL_LIGHT1);
  }
  const GLfloat no_spec[4] = {0.0f, 0.0f, 0.0f, 1.0f};
  glMaterialfv(GL_FRONT_AND_BACK, GL_SPECULAR, no_spec);
  glMaterialf(GL_FRONT_AND_BACK, GL_SHININESS, 0.0f);
}

void DrawSolids(const Scene& scene, const std::vector<std::shared_ptr<const Mesh>>& meshes) {
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDepthMask(GL_TRUE);
  SetUpLighting(scene.lighting);
  for (const Obstacle& o : scene.obstacles) DrawBox(o);
  for (const Arrow& a : scene.arrows) DrawArrow(a);

  // opaque robots
  glEnableClientState(GL_VERTEX_ARRAY);
  glEnableClientState(GL_NORMAL_ARRAY);
  for (std::size_t i = 0; i < scene.robots.size(); ++i) {
    if (!scene.robots[i].ghost) DrawMesh(*meshes[i], scene.robots[i], true);
  }
  // ghosts: their depth first, then their colour over it, so only their front surface blends
  const bool any_ghost = std::any_of(scene.robots.begin(), scene.robots.end(),
                                     [](const RobotInstance& r) { return r.ghost; });
  if (any_ghost) {
    glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
    for (std::size_t i = 0; i < scene.robots.size(); ++i) {
      if (scene.robots[i].ghost) DrawMesh(*meshes[i], scene.robots[i], false);
    }
    glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    glDepthFunc(GL_LEQUAL);
    glDepthMask(GL_FALSE);
    for (std::size_t i = 0; i < scene.robots.size(); ++i) {
      if (scene.robots[i].ghost) DrawMesh(*meshes[i], scene.robots[i], true);
    }
    glDepthMask(GL_TRUE);
    glDepthFunc(GL_LESS);
  }
  glDisableClientState(GL_NORMAL_ARRAY);
  glDisableClientState(GL_VERTEX_ARRAY);
  glDisable(GL_LIGHTING);
}

// screen-space overlay: the scale bar's label
void DrawOverlay(const Scene& scene, const ScaleBar& bar, const FrameSetup& f) {
  if (!bar.visible) return;
  glMatrixMode(GL_PROJECTION);
  glLoadIdentity();
  glOrtho(0.0, f.out_width, f.out_height, 0.0, -1.0, 1.0);  // output pixels, y down
  glMatrixMode(GL_MODELVIEW);
  glLoadIdentity();
  glDisable(GL_DEPTH_TEST);
  const Eigen::Vector2d a = ProjectToPixel(scene.camera, f.out_width, f.out_height, bar.start);
  const Eigen::Vector2d b = ProjectToPixel(scene.camera, f.out_width, f.out_height, bar.end);
  const double height = std::clamp(f.out_height / 48.0, 8.0, 28.0);
  const std::string label = LengthLabel(bar.length_m);
  const double x = 0.5 * (a.x() + b.x()) - 0.5 * TextWidth(label, height);
  const double y = std::min(a.y(), b.y()) - 8.0 - 1.6 * height;
  Colour(scene.ground.scale_bar_colour);
  glLineWidth(F(std::max(1.0, height / 7.0) * f.px));
  DrawText(label, x, y, height);
}

}  // namespace

class OsmesaBackend final : public RenderBackend {
 public:
  RenderResult Draw(const Scene& scene,
                    const std::vector<std::shared_ptr<const Mesh>>& meshes) override;
  std::string description() const override { return context_ ? context_->description : ""; }

 private:
  std::unique_ptr<Context> context_;
};

RenderResult OsmesaBackend::Draw(const Scene& scene,
                                 const std::vector<std::shared_ptr<const Mesh>>& meshes) {
  RenderResult result;
  // the context, made once
  if (!context_) {
    auto c = std::make_unique<Context>();
    const int attribs[] = {OSMESA_FORMAT,
                           OSMESA_RGBA,
                           OSMESA_DEPTH_BITS,
                           24,
                           OSMESA_STENCIL_BITS,
                           8,
                           OSMESA_PROFILE,
                           OSMESA_COMPAT_PROFILE,
                           0};
    c->osmesa = OSMesaCreateContextAttribs(attribs, nullptr);
    if (c->osmesa == nullptr || !c->MakeCurrent()) {
      result.error = "render: cannot create an OSMesa context";
      return result;
    }
    glGetIntegerv(GL_MAX_SAMPLES, &c->max_samples);
    glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &c->max_size);
    auto str = [](GLenum e) {
      const GLubyte* s = glGetString(e);
      return s ? std::string(reinterpret_cast<const char*>(s)) : std::string("?");
    };
    c->description = str(GL_RENDERER) + ", OpenGL " + str(GL_VERSION);
    context_ = std::move(c);
  } else if (!context_->MakeCurrent()) {
    result.error = "render: cannot make the OSMesa context current";
    return result;
  }
  Context& ctx = *context_;

  // anti-aliasing: multisampling where the GL has it, else supersampling
  const Antialiasing& aa = scene.antialiasing;
  int samples = 1;
  int factor = 1;
  const int wanted = aa.samples;
  const int supersample = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(wanted))));
  switch (aa.mode) {
    case Antialiasing::Mode::kAuto:
      if (wanted > 1 && ctx.max_samples >= 2) {
        samples = std::min(wanted, static_cast<int>(ctx.max_samples));
      } else {
        factor = supersample;
      }
      break;
    case Antialiasing::Mode::kMultisample:
      if (wanted > 1 && ctx.max_samples < 2) {
        result.error = "render: the GL offers no multisampling (use supersample)";
        return result;
      }
      samples = std::min(wanted, std::max(1, static_cast<int>(ctx.max_samples)));
      break;
    case Antialiasing::Mode::kSupersample:
      factor = supersample;
      break;
    case Antialiasing::Mode::kNone:
      break;
  }
  FrameSetup f;
  f.out_width = scene.width_px;
  f.out_height = scene.height_px;
  f.width = scene.width_px * factor;
  f.height = scene.height_px * factor;
  f.px = factor;
  if (f.width > ctx.max_size || f.height > ctx.max_size) {
    result.error = "render: " + std::to_string(f.width) + "x" + std::to_string(f.height) +
                   " exceeds the GL's largest framebuffer (" + std::to_string(ctx.max_size) + ")";
    return result;
  }
  if (std::string e = ctx.Framebuffers(f.width, f.height, samples); !e.empty()) {
    result.error = e;
    return result;
  }
  result.antialiasing = samples > 1  ? "msaa " + std::to_string(samples) + "x"
                        : factor > 1 ? "supersample " + std::to_string(factor) + "x"
                                     : "none";

  // draw: the flat layers on the ground, the solids, the overlay
  glBindFramebuffer(GL_FRAMEBUFFER, samples > 1 ? ctx.ms_fbo : ctx.fbo);
  glViewport(0, 0, f.width, f.height);
  glDisable(GL_CULL_FACE);
  glDisable(GL_DITHER);
  glClearColor(scene.background.r, scene.background.g, scene.background.b, scene.background.a);
  glClearDepth(1.0);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT);
  const double aspect = static_cast<double>(scene.width_px) / scene.height_px;
  const Eigen::Matrix4d P = ProjectionMatrix(scene.camera, aspect);
  const Eigen::Matrix4d V = ViewMatrix(scene.camera);
  glMatrixMode(GL_PROJECTION);
  glLoadMatrixd(P.data());
  glMatrixMode(GL_MODELVIEW);
  glLoadMatrixd(V.data());
  DrawFlatLayers(scene, f);
  const ScaleBar bar = PlaceScaleBar(scene);
  DrawScaleBarOnGround(scene, bar, f);
  DrawSolids(scene, meshes);
  DrawOverlay(scene, bar, f);

  // resolve the samples and read the pixels back (GL rows run bottom-up)
  if (samples > 1) {
    glBindFramebuffer(GL_READ_FRAMEBUFFER, ctx.ms_fbo);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, ctx.fbo);
    glBlitFramebuffer(0, 0, f.width, f.height, 0, 0, f.width, f.height, GL_COLOR_BUFFER_BIT,
                      GL_NEAREST);
  }
  glBindFramebuffer(GL_READ_FRAMEBUFFER, ctx.fbo);
  std::vector<std::uint8_t> pixels(4u * static_cast<std::size_t>(f.width) * f.height);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, f.width, f.height, GL_RGBA, GL_UNSIGNED_BYTE, pixels.data());
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  if (const GLenum e = glGetError(); e != GL_NO_ERROR) {
    result.error = "render: OpenGL error " + std::to_string(e);
    return result;
  }

  // flip to top-down rows, averaging factor x factor blocks when supersampled
  Image& image = result.image;
  image.width_px = scene.width_px;
  image.height_px = scene.height_px;
  image.rgba.resize(4u * static_cast<std::size_t>(image.width_px) * image.height_px);
  const std::size_t fw = static_cast<std::size_t>(f.width);
  const int n = factor * factor;
  for (int y = 0; y < image.height_px; ++y) {
    std::uint8_t* out = image.rgba.data() + 4u * static_cast<std::size_t>(y) * image.width_px;
    const int src_y0 = (image.height_px - 1 - y) * factor;
    if (factor == 1) {
      std::copy_n(pixels.data() + 4u * fw * static_cast<std::size_t>(src_y0), 4u * fw, out);
      continue;
    }
    for (int x = 0; x < image.width_px; ++x) {
      for (int ch = 0; ch < 4; ++ch) {
        int sum = 0;
        for (int dy = 0; dy < factor; ++dy) {
          const std::uint8_t* row = pixels.data() + 4u * fw * static_cast<std::size_t>(src_y0 + dy);
          for (int dx = 0; dx < factor; ++dx) sum += row[4 * (x * factor + dx) + ch];
        }
        out[4 * x + ch] = static_cast<std::uint8_t>((sum + n / 2) / n);
      }
    }
  }
  return result;
}

}  // namespace twistbench::render

// the module's one entry point (kMakeRenderBackend): a new backend, owned by the caller
extern "C" twistbench::render::RenderBackend* twistbench_make_osmesa_backend() {
  return new twistbench::render::OsmesaBackend();
}
