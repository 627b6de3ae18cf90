// mjcf2model's conversion (mjcf_convert.h) on MJCF that tests/fuzz (fuzz_mjcf) found
// mis-converted: a name with a control character went raw into a string literal (a newline
// breaks the header), a site on the world body became a frame on node -1 (core/model indexes
// its nodes with it), two keyframes could give the same member kKey_<name>, a geom of size
// "inf" gave kInf mass and "-nan" inertia entries. Inputs: tests/fuzz/corpus/mjcf/
// regression_control_char_name.xml, world_site.xml, key_names.xml, regression_infinite_size.xml.
#include <mujoco/mujoco.h>

#include <cstring>
#include <string>

#include "mjcf_convert.h"

#include <CppUTest/TestHarness.h>
// after TestHarness.h (it needs SimpleString)
#include <CppUTest/MemoryLeakWarningPlugin.h>

namespace {

mjVFS g_vfs;  // large: static storage

mjModel* load(const char* xml) {
  mj_defaultVFS(&g_vfs);
  const int size = static_cast<int>(std::strlen(xml));
  if (mj_makeEmptyFileVFS(&g_vfs, "t.xml", size) != 0) return nullptr;
  std::memcpy(g_vfs.filedata[mj_findFileVFS(&g_vfs, "t.xml")], xml, static_cast<size_t>(size));
  char err[500] = {0};
  // MuJoCo 2.2.2's XML compiler keeps allocations of its own (as in tests/model's oracle):
  // the leak detector watches the conversion, not the load.
  MemoryLeakWarningPlugin::saveAndDisableNewDeleteOverloads();
  mjModel* m = mj_loadXML("t.xml", &g_vfs, err, sizeof err);
  MemoryLeakWarningPlugin::restoreNewDeleteOverloads();
  mj_deleteVFS(&g_vfs);
  return m;
}

// The error message of describe_mjcf, "" if it accepted the model.
std::string refusal(const char* xml) {
  mjModel* m = load(xml);
  if (m == nullptr) return "MuJoCo refused";
  std::string msg;
  try {
    hqpctl::tools::describe_mjcf(m);
  } catch (const hqpctl::tools::MjcfError& e) {
    msg = e.what();
  }
  mj_deleteModel(m);
  return msg;
}

}  // namespace

TEST_GROUP(MjcfConvert){};

TEST(MjcfConvert, NamesAreEscapedInTheHeaderLiterals) {
  mjModel* m = load(R"(<mujoco><worldbody><body name="q&quot;u\o&#10;te">
      <joint name="j" type="hinge"/><geom size="0.1"/><site name="s"/></body></worldbody></mujoco>)");
  CHECK_TRUE(m != nullptr);
  const hqpctl::tools::MjcfDescription d = hqpctl::tools::describe_mjcf(m);
  mj_deleteModel(m);
  STRCMP_EQUAL("q\"u\\o\nte", d.nodes[0].name.c_str());
  const std::string h = hqpctl::tools::description_header(d, "T", "t.xml");
  // quote and backslash escaped, the newline as a 3-digit octal escape
  CHECK_TRUE(h.find(R"({"q\"u\\o\012te", -1, JointType::kRevolute)") != std::string::npos);
}

TEST(MjcfConvert, SitesOnTheWorldBodyAreRefused) {
  STRCMP_CONTAINS("on the world body", refusal(R"(<mujoco><worldbody><site name="target" pos="1 0 0"/>
      <body name="link"><joint type="hinge"/><geom size="0.1"/></body></worldbody></mujoco>)")
                                           .c_str());
  STRCMP_EQUAL("", refusal(R"(<mujoco><worldbody><body name="link"><joint type="hinge"/>
      <geom size="0.1"/><site name="tip"/></body></worldbody></mujoco>)")
                       .c_str());
}

TEST(MjcfConvert, KeyframesWithTheSameIdentifierAreRefused) {
  STRCMP_CONTAINS("both named kKey_a_b",
                  refusal(R"(<mujoco><worldbody><body><joint type="slide"/><geom size="0.1"/></body></worldbody>
      <keyframe><key name="a-b" qpos="0.1"/><key name="a_b" qpos="0.2"/></keyframe></mujoco>)")
                      .c_str());
  // an unnamed key is kKey_key<index>: a key named like that collides too
  STRCMP_CONTAINS("both named kKey_key1",
                  refusal(R"(<mujoco><worldbody><body><joint type="slide"/><geom size="0.1"/></body></worldbody>
      <keyframe><key name="key1" qpos="0.1"/><key qpos="0.2"/></keyframe></mujoco>)")
                      .c_str());
}

TEST(MjcfConvert, NonFiniteMassOrInertiaIsRefused) {
  STRCMP_CONTAINS("body link: non-finite", refusal(R"(<mujoco><worldbody><body name="link">
      <joint type="hinge"/><geom type="sphere" size="inf"/></body></worldbody></mujoco>)")
                                               .c_str());
  STRCMP_EQUAL("", refusal(R"(<mujoco><worldbody><body name="link"><joint type="hinge" limited="true" range="-1 1"/>
      <geom type="sphere" size="0.1"/></body></worldbody></mujoco>)")
                       .c_str());
}
