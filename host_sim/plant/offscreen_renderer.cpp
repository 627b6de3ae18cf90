#include "host_sim/plant/offscreen_renderer.h"

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <mujoco/mujoco.h>

#include <cstdint>
#include <cstdio>
#include <cstring>

namespace hqpctl::sim {

struct OffscreenRenderer::Impl {
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext context = EGL_NO_CONTEXT;
  mjvScene scene;
  mjvCamera camera;
  mjvOption option;
  mjrContext con;
  bool mj_ready = false;
};

OffscreenRenderer::OffscreenRenderer() : impl_(std::make_unique<Impl>()) {}

OffscreenRenderer::~OffscreenRenderer() {
  if (impl_->mj_ready) {
    mjr_freeContext(&impl_->con);
    mjv_freeScene(&impl_->scene);
  }
  if (impl_->display != EGL_NO_DISPLAY) {
    eglMakeCurrent(impl_->display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    if (impl_->context != EGL_NO_CONTEXT) eglDestroyContext(impl_->display, impl_->context);
    eglTerminate(impl_->display);
  }
}

bool OffscreenRenderer::init(const MujocoPlant& plant, int width, int height, std::string* error) {
  // Mesa's surfaceless platform: the default display and the "device" platform failed on the
  // project's machines (notes), this one works with software GL.
  auto get_platform_display =
      reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
  if (!get_platform_display) {
    *error = "EGL has no eglGetPlatformDisplayEXT";
    return false;
  }
  impl_->display = get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  EGLint major = 0, minor = 0;
  if (impl_->display == EGL_NO_DISPLAY || !eglInitialize(impl_->display, &major, &minor)) {
    *error = "cannot initialize EGL on the surfaceless platform (Mesa: libgl1-mesa-dri, libegl-mesa0)";
    impl_->display = EGL_NO_DISPLAY;
    return false;
  }
  // EGL_SURFACE_TYPE defaults to windows, which the surfaceless platform has none of.
  const EGLint config_attribs[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RED_SIZE,        8,
                                   EGL_GREEN_SIZE,   8,               EGL_BLUE_SIZE,       8,
                                   EGL_DEPTH_SIZE,   24,              EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT,
                                   EGL_NONE};
  EGLConfig config;
  EGLint n = 0;
  if (!eglChooseConfig(impl_->display, config_attribs, &config, 1, &n) || n < 1) {
    *error = "no EGL config with OpenGL";
    return false;
  }
  if (!eglBindAPI(EGL_OPENGL_API)) {
    *error = "eglBindAPI(EGL_OPENGL_API) failed";
    return false;
  }
  impl_->context = eglCreateContext(impl_->display, config, EGL_NO_CONTEXT, nullptr);
  if (impl_->context == EGL_NO_CONTEXT ||
      !eglMakeCurrent(impl_->display, EGL_NO_SURFACE, EGL_NO_SURFACE, impl_->context)) {
    *error = "cannot create/bind a surfaceless OpenGL context";
    return false;
  }
  const mjModel* m = plant.mj_model();
  mjv_defaultScene(&impl_->scene);
  mjv_defaultCamera(&impl_->camera);
  mjv_defaultOption(&impl_->option);
  mjr_defaultContext(&impl_->con);
  mjv_makeScene(m, &impl_->scene, 2000);
  mjr_makeContext(m, &impl_->con, mjFONTSCALE_100);
  impl_->mj_ready = true;
  mjr_setBuffer(mjFB_OFFSCREEN, &impl_->con);
  if (impl_->con.currentBuffer != mjFB_OFFSCREEN) {
    *error = "MuJoCo has no offscreen buffer in this GL context";
    return false;
  }
  width_ = width < m->vis.global.offwidth ? width : m->vis.global.offwidth;
  height_ = height < m->vis.global.offheight ? height : m->vis.global.offheight;
  impl_->camera.type = mjCAMERA_FREE;
  impl_->camera.distance = 1.3;
  impl_->camera.azimuth = 135.0;   // from the front-left
  impl_->camera.elevation = -20.0;
  return true;
}

bool OffscreenRenderer::render(const MujocoPlant& plant, std::vector<unsigned char>* rgb) {
  if (!impl_->mj_ready) return false;
  const BaseState b = plant.base();
  for (int k = 0; k < 3; ++k) impl_->camera.lookat[k] = b.position[static_cast<std::size_t>(k)];
  impl_->camera.lookat[2] = 0.15;  // between floor and trunk: the feet stay in the picture
  mjv_updateScene(plant.mj_model(), plant.mj_data(), &impl_->option, nullptr, &impl_->camera, mjCAT_ALL,
                  &impl_->scene);
  const mjrRect viewport = {0, 0, width_, height_};
  mjr_render(viewport, &impl_->scene, &impl_->con);
  std::vector<unsigned char> flipped(static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_) * 3);
  mjr_readPixels(flipped.data(), nullptr, viewport, &impl_->con);
  rgb->resize(flipped.size());
  const std::size_t row = static_cast<std::size_t>(width_) * 3;
  for (int y = 0; y < height_; ++y) {  // OpenGL's first row is the bottom one
    std::memcpy(rgb->data() + static_cast<std::size_t>(y) * row,
                flipped.data() + static_cast<std::size_t>(height_ - 1 - y) * row, row);
  }
  return true;
}

namespace {

std::uint32_t crc32(const unsigned char* p, std::size_t n, std::uint32_t c = 0xFFFFFFFFu) {
  for (std::size_t i = 0; i < n; ++i) {
    c ^= p[i];
    for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xEDB88320u & (0u - (c & 1u)));
  }
  return c;
}

void put32(std::vector<unsigned char>& v, std::uint32_t x) {
  for (int s = 24; s >= 0; s -= 8) v.push_back(static_cast<unsigned char>(x >> s));
}

void chunk(std::FILE* f, const char* type, const std::vector<unsigned char>& data) {
  std::vector<unsigned char> c;
  put32(c, static_cast<std::uint32_t>(data.size()));
  c.insert(c.end(), type, type + 4);
  c.insert(c.end(), data.begin(), data.end());
  const std::uint32_t crc = crc32(c.data() + 4, c.size() - 4) ^ 0xFFFFFFFFu;
  put32(c, crc);
  std::fwrite(c.data(), 1, c.size(), f);
}

}  // namespace

bool write_png(const std::string& path, int width, int height, const std::vector<unsigned char>& rgb) {
  if (width <= 0 || height <= 0 || rgb.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 3)
    return false;
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return false;
  static const unsigned char sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  std::fwrite(sig, 1, 8, f);
  std::vector<unsigned char> ihdr;
  put32(ihdr, static_cast<std::uint32_t>(width));
  put32(ihdr, static_cast<std::uint32_t>(height));
  ihdr.insert(ihdr.end(), {8, 2, 0, 0, 0});  // 8-bit RGB, deflate, no filter, no interlace
  chunk(f, "IHDR", ihdr);
  // Raw scanlines (filter byte 0), wrapped in zlib stored blocks of at most 65535 bytes.
  std::vector<unsigned char> raw;
  const std::size_t row = static_cast<std::size_t>(width) * 3;
  for (int y = 0; y < height; ++y) {
    raw.push_back(0);
    raw.insert(raw.end(), rgb.begin() + static_cast<std::ptrdiff_t>(y * row),
               rgb.begin() + static_cast<std::ptrdiff_t>((y + 1) * row));
  }
  std::vector<unsigned char> z = {0x78, 0x01};
  for (std::size_t pos = 0; pos < raw.size() || pos == 0;) {
    const std::size_t n = raw.size() - pos > 65535 ? 65535 : raw.size() - pos;
    z.push_back(pos + n == raw.size() ? 1 : 0);
    z.push_back(static_cast<unsigned char>(n & 0xFF));
    z.push_back(static_cast<unsigned char>(n >> 8));
    z.push_back(static_cast<unsigned char>(~n & 0xFF));
    z.push_back(static_cast<unsigned char>((~n >> 8) & 0xFF));
    z.insert(z.end(), raw.begin() + static_cast<std::ptrdiff_t>(pos), raw.begin() + static_cast<std::ptrdiff_t>(pos + n));
    pos += n;
    if (n == 0) break;
  }
  std::uint32_t a = 1, b = 0;  // Adler-32 of the raw data
  for (unsigned char c : raw) {
    a = (a + c) % 65521u;
    b = (b + a) % 65521u;
  }
  put32(z, (b << 16) | a);
  chunk(f, "IDAT", z);
  chunk(f, "IEND", {});
  return std::fclose(f) == 0;
}

}  // namespace hqpctl::sim
