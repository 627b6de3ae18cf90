// Headless rendering (EGL surfaceless + Mesa software GL): a picture of the standing robot is
// not blank, shows the blue trunk in the middle and the grey floor below it, and the PNG
// writer's file is a valid PNG: signature, chunk CRCs, IHDR, and its IDAT inflated by zlib and
// unfiltered here (all five PNG filter types, the specification's Paeth predictor) gives back
// exactly the rendered pixels.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "host_sim/plant/offscreen_renderer.h"

#include <zlib.h>

#include <CppUTest/TestHarness.h>
// after TestHarness.h (it needs SimpleString)
#include <CppUTest/MemoryLeakWarningPlugin.h>

using namespace hqpctl::sim;

#if defined(__SANITIZE_ADDRESS__)
// Mesa's EGL driver, loaded with dlopen and unloaded at exit, leaves 112 bytes in 2 calloc
// blocks that LeakSanitizer reports at process exit from an "<unknown module>": nothing of ours
// (our renderer frees what it creates, valgrind agrees). Leak checking is off for this binary only.
extern "C" const char* __asan_default_options();
extern "C" const char* __asan_default_options() { return "detect_leaks=0"; }
#endif

namespace {
std::uint32_t be32(const std::string& s, std::size_t i) {
  return (static_cast<std::uint32_t>(static_cast<unsigned char>(s[i])) << 24) |
         (static_cast<std::uint32_t>(static_cast<unsigned char>(s[i + 1])) << 16) |
         (static_cast<std::uint32_t>(static_cast<unsigned char>(s[i + 2])) << 8) |
         static_cast<std::uint32_t>(static_cast<unsigned char>(s[i + 3]));
}
std::uint32_t crc(const std::string& s, std::size_t from, std::size_t n) {
  std::uint32_t c = 0xFFFFFFFFu;
  for (std::size_t i = from; i < from + n; ++i) {
    c ^= static_cast<unsigned char>(s[i]);
    for (int k = 0; k < 8; ++k) c = (c & 1u) ? (c >> 1) ^ 0xEDB88320u : c >> 1;
  }
  return c ^ 0xFFFFFFFFu;
}
int paeth(int a, int b, int c) {  // PNG specification, filter type 4
  const int p = a + b - c;
  const int pa = std::abs(p - a), pb = std::abs(p - b), pc = std::abs(p - c);
  if (pa <= pb && pa <= pc) return a;
  return pb <= pc ? b : c;
}
// Reverses the per-scanline filters of an 8-bit RGB image (3 bytes per pixel); false on an
// unknown filter type or a size mismatch.
bool unfilter(const std::vector<unsigned char>& z, int w, int h, std::vector<unsigned char>* rgb) {
  const std::size_t row = static_cast<std::size_t>(w) * 3;
  if (z.size() != static_cast<std::size_t>(h) * (row + 1)) return false;
  rgb->assign(static_cast<std::size_t>(h) * row, 0);
  for (int y = 0; y < h; ++y) {
    const unsigned char* in = z.data() + static_cast<std::size_t>(y) * (row + 1);
    unsigned char* out = rgb->data() + static_cast<std::size_t>(y) * row;
    const unsigned char* up = y > 0 ? out - row : nullptr;
    for (std::size_t i = 0; i < row; ++i) {
      const int a = i >= 3 ? out[i - 3] : 0;
      const int b = up ? up[i] : 0;
      const int c = (up && i >= 3) ? up[i - 3] : 0;
      int pred = 0;
      switch (in[0]) {
        case 0:
          pred = 0;
          break;
        case 1:
          pred = a;
          break;
        case 2:
          pred = b;
          break;
        case 3:
          pred = (a + b) / 2;
          break;
        case 4:
          pred = paeth(a, b, c);
          break;
        default:
          return false;
      }
      out[i] = static_cast<unsigned char>(in[1 + i] + pred);
    }
  }
  return true;
}
}  // namespace

TEST_GROUP(Render){// See test_plant.cpp: libmujoco and Mesa allocate through the replaced operator new.
                   void setup() override{MemoryLeakWarningPlugin::saveAndDisableNewDeleteOverloads();
}
void teardown() override { MemoryLeakWarningPlugin::restoreNewDeleteOverloads(); }
}
;

TEST(Render, TheStandingRobotIsInThePicture) {
  MujocoPlant p;
  p.load(HQPCTL_QUADRUPED_MJCF);
  std::vector<double> q;
  p.keyframe_joints("stand", &q);
  p.reset(q.data());
  OffscreenRenderer r;
  std::string err;
  CHECK_TEXT(r.init(p, 320, 240, &err), err.c_str());
  std::vector<unsigned char> img;
  CHECK_TRUE(r.render(p, &img));
  LONGS_EQUAL(320 * 240 * 3, img.size());
  // Trunk: rgba 0.3 0.4 0.6 (blue dominates) in the middle of the picture; floor: grey.
  int blue_center = 0, grey_bottom = 0;
  for (int y = 0; y < 240; ++y) {
    for (int x = 0; x < 320; ++x) {
      const unsigned char* px = &img[static_cast<std::size_t>((y * 320 + x) * 3)];
      const bool blue = px[2] > px[0] + 25 && px[2] > 60;
      const bool grey = std::abs(px[0] - px[1]) < 12 && std::abs(px[1] - px[2]) < 12 && px[0] > 90;
      if (blue && y > 60 && y < 180 && x > 80 && x < 240) ++blue_center;
      if (grey && y > 200) ++grey_bottom;
    }
  }
  const std::string path = std::string(HQPCTL_TEST_TMP) + "/render_test.png";
  CHECK_TRUE(write_png(path, 320, 240, img));
  std::printf("\n  render: %d blue trunk pixels in the centre, %d grey floor pixels at the bottom\n", blue_center,
              grey_bottom);
  CHECK_TRUE(blue_center > 1000);  // the lit top of the trunk: ~1600 px at 320 x 240
  CHECK_TRUE(grey_bottom > 2000);
  std::string s;
  {
    std::FILE* f = std::fopen(path.c_str(), "rb");
    CHECK_TRUE(f != nullptr);
    char buf[65536];
    for (std::size_t n; (n = std::fread(buf, 1, sizeof(buf), f)) > 0;) s.append(buf, n);
    std::fclose(f);
  }
  CHECK_TRUE(s.size() > 8 && s.compare(0, 8, std::string("\x89PNG\r\n\x1a\n", 8)) == 0);
  // Walk the chunks: each CRC over type + data must match; IHDR says 320 x 240 RGB8.
  std::size_t i = 8;
  int chunks = 0;
  bool iend = false;
  std::string idat;
  while (i + 12 <= s.size()) {
    const std::uint32_t len = be32(s, i);
    const std::string type = s.substr(i + 4, 4);
    CHECK_TRUE(i + 12 + len <= s.size());
    LONGS_EQUAL(crc(s, i + 4, 4 + len), be32(s, i + 8 + len));
    if (type == "IHDR") {
      LONGS_EQUAL(320, be32(s, i + 8));
      LONGS_EQUAL(240, be32(s, i + 12));
      LONGS_EQUAL(8, static_cast<unsigned char>(s[i + 16]));
      LONGS_EQUAL(2, static_cast<unsigned char>(s[i + 17]));
    }
    if (type == "IDAT") idat.append(s, i + 8, len);
    iend = type == "IEND";
    i += 12 + len;
    ++chunks;
  }
  CHECK_TRUE(iend);
  LONGS_EQUAL(3, chunks);
  LONGS_EQUAL(s.size(), i);
  // The image data: one zlib stream of 240 filtered scanlines of 1 + 960 bytes, compressed.
  const std::size_t raw_size = 240u * (1 + 320 * 3);
  std::vector<unsigned char> raw(raw_size + 1);  // one spare byte: a longer stream is caught
  uLongf raw_len = static_cast<uLongf>(raw.size());
  LONGS_EQUAL(Z_OK, uncompress(raw.data(), &raw_len, reinterpret_cast<const Bytef*>(idat.data()),
                               static_cast<uLong>(idat.size())));
  LONGS_EQUAL(raw_size, raw_len);
  raw.resize(raw_len);
  std::printf("  png: IDAT %zu bytes for %zu bytes of scanlines\n", idat.size(), raw_size);
  CHECK_TRUE(idat.size() < raw_size / 2);  // deflated, not stored
  std::vector<unsigned char> decoded;
  CHECK_TRUE(unfilter(raw, 320, 240, &decoded));
  CHECK_TRUE(decoded == img);
}
