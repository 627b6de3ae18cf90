#include "host_sim/plant/offscreen_renderer.h"

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <mujoco/mujoco.h>
#include <zlib.h>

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
  const EGLint config_attribs[] = {
      EGL_SURFACE_TYPE,    EGL_PBUFFER_BIT, EGL_RED_SIZE, 8, EGL_GREEN_SIZE, 8, EGL_BLUE_SIZE, 8, EGL_DEPTH_SIZE, 24,
      EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT,  EGL_NONE};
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
  impl_->camera.azimuth = 135.0;  // from the front-left
  impl_->camera.elevation = -20.0;
  return true;
}

bool OffscreenRenderer::render(const MujocoPlant& plant, std::vector<unsigned char>* rgb) {
  if (!impl_->mj_ready) return false;
  const BaseState b = plant.base();
  for (int k = 0; k < 3; ++k) impl_->camera.lookat[k] = b.position[static_cast<std::size_t>(k)];
  impl_->camera.lookat[2] = 0.15;  // between floor and trunk: the feet stay in the picture
  mjv_updateScene(plant.mj_model(), plant.mj_data(), &impl_->option, nullptr, &impl_->camera, mjCAT_ALL, &impl_->scene);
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

void put32(std::vector<unsigned char>& v, std::uint32_t x) {
  for (int s = 24; s >= 0; s -= 8) v.push_back(static_cast<unsigned char>(x >> s));
}

// length, type, data, CRC-32 (zlib's, over type and data)
bool chunk(std::FILE* f, const char* type, const std::vector<unsigned char>& data) {
  std::vector<unsigned char> c;
  put32(c, static_cast<std::uint32_t>(data.size()));
  c.insert(c.end(), type, type + 4);
  c.insert(c.end(), data.begin(), data.end());
  const uLong crc = ::crc32(0L, c.data() + 4, static_cast<uInt>(c.size() - 4));
  put32(c, static_cast<std::uint32_t>(crc));
  return std::fwrite(c.data(), 1, c.size(), f) == c.size();
}

}  // namespace

bool write_png(const std::string& path, int width, int height, const std::vector<unsigned char>& rgb) {
  if (width <= 0 || height <= 0 || rgb.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 3)
    return false;
  // Scanlines with PNG filter 1 (Sub: each byte minus the byte of the pixel to its left), which
  // turns the renderer's smooth shading into runs of small values that deflate compresses well.
  const std::size_t row = static_cast<std::size_t>(width) * 3;
  std::vector<unsigned char> raw(static_cast<std::size_t>(height) * (row + 1));
  for (int y = 0; y < height; ++y) {
    const unsigned char* in = rgb.data() + static_cast<std::size_t>(y) * row;
    unsigned char* out = raw.data() + static_cast<std::size_t>(y) * (row + 1);
    out[0] = 1;
    for (std::size_t i = 0; i < row; ++i) out[1 + i] = static_cast<unsigned char>(in[i] - (i >= 3 ? in[i - 3] : 0));
  }
  uLongf zlen = compressBound(static_cast<uLong>(raw.size()));
  std::vector<unsigned char> z(zlen);
  if (compress2(z.data(), &zlen, raw.data(), static_cast<uLong>(raw.size()), Z_BEST_COMPRESSION) != Z_OK) return false;
  z.resize(zlen);
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return false;
  static const unsigned char sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  bool ok = std::fwrite(sig, 1, 8, f) == 8;
  std::vector<unsigned char> ihdr;
  put32(ihdr, static_cast<std::uint32_t>(width));
  put32(ihdr, static_cast<std::uint32_t>(height));
  ihdr.insert(ihdr.end(), {8, 2, 0, 0, 0});  // 8-bit RGB, deflate, adaptive filters, no interlace
  ok = chunk(f, "IHDR", ihdr) && ok;
  ok = chunk(f, "IDAT", z) && ok;
  ok = chunk(f, "IEND", {}) && ok;
  return std::fclose(f) == 0 && ok;
}

}  // namespace hqpctl::sim
