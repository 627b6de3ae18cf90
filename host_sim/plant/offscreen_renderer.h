#pragma once
// Headless pictures of the plant: MuJoCo's renderer in an EGL context on Mesa's "surfaceless"
// platform (software GL, no display, no GPU), reading the offscreen buffer back. Host only and
// optional: built when EGL and libOpenGL are found (libegl-dev, libopengl-dev, libgl1-mesa-dri);
// needs zlib (zlib1g-dev) for the PNG writer.
#include <memory>
#include <string>
#include <vector>

#include "host_sim/plant/mujoco_plant.h"

namespace hqpctl::sim {

class OffscreenRenderer {
 public:
  OffscreenRenderer();
  ~OffscreenRenderer();
  OffscreenRenderer(const OffscreenRenderer&) = delete;
  OffscreenRenderer& operator=(const OffscreenRenderer&) = delete;

  // Creates the GL context and MuJoCo's render context for this plant's model. The image size
  // is clamped to the model's offscreen buffer (visual/global offwidth, offheight).
  bool init(const MujocoPlant& plant, int width, int height, std::string* error);
  // Renders the current state, camera looking at the base from the front-left; rgb is
  // width*height*3 bytes, top row first.
  bool render(const MujocoPlant& plant, std::vector<unsigned char>* rgb);
  int width() const { return width_; }
  int height() const { return height_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  int width_ = 0;
  int height_ = 0;
};

// Writes an 8-bit RGB PNG (rgb: width*height*3 bytes, top row first), deflate-compressed by
// zlib. False on bad sizes or an I/O error.
bool write_png(const std::string& path, int width, int height, const std::vector<unsigned char>& rgb);

}  // namespace hqpctl::sim
