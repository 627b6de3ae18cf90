// core/model vs MuJoCo for the humanoid (host_sim/models/humanoid.xml), double and float.
#include "core/model/robots/humanoid.h"
#include "model_checks.h"

using hqpctl::model::robots::Humanoid;
namespace t = hqpctl::test;

static const char* const kXml = HQPCTL_MODELS_DIR "/humanoid.xml";

TEST_GROUP(HumanoidDouble){};
TEST(HumanoidDouble, MassMatrix) { t::check_mass_matrix<double, Humanoid>(kXml, "M"); }
TEST(HumanoidDouble, BiasAndGravity) { t::check_bias_and_gravity<double, Humanoid>(kXml, ""); }
TEST(HumanoidDouble, FrameJacobians) { t::check_frame_jacobians<double, Humanoid>(kXml, ""); }
TEST(HumanoidDouble, FrameBiasAcceleration) { t::check_frame_bias_acceleration<double, Humanoid>(kXml, "", true); }
TEST(HumanoidDouble, Centroidal) { t::check_centroidal<double, Humanoid>(kXml, ""); }
TEST(HumanoidDouble, Aba) { t::check_aba<double, Humanoid>(kXml, ""); }
TEST(HumanoidDouble, NoAllocations) { t::check_no_allocations<double, Humanoid>(kXml); }

TEST_GROUP(HumanoidFloat){};
TEST(HumanoidFloat, MassMatrix) { t::check_mass_matrix<float, Humanoid>(kXml, "M"); }
TEST(HumanoidFloat, BiasAndGravity) { t::check_bias_and_gravity<float, Humanoid>(kXml, ""); }
TEST(HumanoidFloat, FrameJacobians) { t::check_frame_jacobians<float, Humanoid>(kXml, ""); }
TEST(HumanoidFloat, FrameBiasAcceleration) { t::check_frame_bias_acceleration<float, Humanoid>(kXml, "", false); }
TEST(HumanoidFloat, Centroidal) { t::check_centroidal<float, Humanoid>(kXml, ""); }
TEST(HumanoidFloat, Aba) { t::check_aba<float, Humanoid>(kXml, ""); }
TEST(HumanoidFloat, NoAllocations) { t::check_no_allocations<float, Humanoid>(kXml); }
