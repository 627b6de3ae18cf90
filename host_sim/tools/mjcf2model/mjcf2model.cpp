// mjcf2model: reads an MJCF file with MuJoCo and writes the constexpr robot description used by
// core/model (see core/model/description.h; the mapping and what is rejected: mjcf_convert.h).
//
//   mjcf2model <model.xml> <out.h> <StructName> [<display path of the xml>]
//
// Exit code 2 (one stderr line) for a file MuJoCo cannot load or the description cannot hold.
#include <mujoco/mujoco.h>

#include <cstdio>
#include <cstdlib>
#include <string>

#include "mjcf_convert.h"

namespace {

[[noreturn]] void fail(const std::string& msg) {
  std::fprintf(stderr, "mjcf2model: %s\n", msg.c_str());
  std::exit(2);
}

void mujoco_error(const char* msg) { fail(std::string("MuJoCo error: ") + msg); }

}  // namespace

int main(int argc, char** argv) {
  if (argc < 4) {
    std::fprintf(stderr, "usage: mjcf2model <model.xml> <out.h> <StructName> [display path]\n");
    return 1;
  }
  mju_user_error = mujoco_error;
  const std::string display = argc > 4 ? argv[4] : argv[1];
  char err[1024] = {0};
  mjModel* m = mj_loadXML(argv[1], nullptr, err, sizeof err);
  if (!m) fail(std::string("cannot load ") + argv[1] + ": " + err);
  std::string o;
  try {
    o = hqpctl::tools::description_header(hqpctl::tools::describe_mjcf(m), argv[3], display);
  } catch (const hqpctl::tools::MjcfError& e) {
    fail(e.what());
  }
  std::FILE* f = std::fopen(argv[2], "wb");
  if (!f) fail(std::string("cannot write ") + argv[2]);
  std::fwrite(o.data(), 1, o.size(), f);
  std::fclose(f);
  mj_deleteModel(m);
  return 0;
}
