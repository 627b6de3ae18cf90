// core/model vs MuJoCo for the quadruped (host_sim/models/quadruped.xml), double and float.
#include "core/model/robots/quadruped.h"
#include "model_checks.h"

using hqpctl::model::robots::Quadruped;
namespace t = hqpctl::test;

static const char* const kXml = HQPCTL_MODELS_DIR "/quadruped.xml";

TEST_GROUP(QuadrupedDouble){};
TEST(QuadrupedDouble, MassMatrix) { t::check_mass_matrix<double, Quadruped>(kXml, "M"); }
TEST(QuadrupedDouble, BiasAndGravity) { t::check_bias_and_gravity<double, Quadruped>(kXml, ""); }
TEST(QuadrupedDouble, FrameJacobians) { t::check_frame_jacobians<double, Quadruped>(kXml, ""); }
TEST(QuadrupedDouble, FrameBiasAcceleration) { t::check_frame_bias_acceleration<double, Quadruped>(kXml, "", true); }
TEST(QuadrupedDouble, Centroidal) { t::check_centroidal<double, Quadruped>(kXml, ""); }
TEST(QuadrupedDouble, Aba) { t::check_aba<double, Quadruped>(kXml, ""); }
TEST(QuadrupedDouble, NoAllocations) { t::check_no_allocations<double, Quadruped>(kXml); }

TEST_GROUP(QuadrupedFloat){};
TEST(QuadrupedFloat, MassMatrix) { t::check_mass_matrix<float, Quadruped>(kXml, "M"); }
TEST(QuadrupedFloat, BiasAndGravity) { t::check_bias_and_gravity<float, Quadruped>(kXml, ""); }
TEST(QuadrupedFloat, FrameJacobians) { t::check_frame_jacobians<float, Quadruped>(kXml, ""); }
TEST(QuadrupedFloat, FrameBiasAcceleration) { t::check_frame_bias_acceleration<float, Quadruped>(kXml, "", false); }
TEST(QuadrupedFloat, Centroidal) { t::check_centroidal<float, Quadruped>(kXml, ""); }
TEST(QuadrupedFloat, Aba) { t::check_aba<float, Quadruped>(kXml, ""); }
TEST(QuadrupedFloat, NoAllocations) { t::check_no_allocations<float, Quadruped>(kXml); }
