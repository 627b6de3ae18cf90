// HQPCTL_ASSERT: with the checks on, an out-of-range index or capacity reaches the installed
// handler with this file's call site unchanged and the failing condition; the handler here
// records the call and leaves by longjmp, so the checked function never reads out of range.
// With the checks off (Release), the condition is not even evaluated.
#include <csetjmp>
#include <cstring>

#include "core/common/assert.h"
#include "core/hqp/hqp_solver.h"
#include "core/model/model.h"
#include "core/model/robots/quadruped.h"
#include "hal/supervision/supervisor.h"

#include <CppUTest/TestHarness.h>

using namespace hqpctl;

namespace {

std::jmp_buf g_escape;
int g_calls = 0;
const char* g_file = nullptr;
const char* g_expression = nullptr;

void record_and_escape(const char* file, int /*line*/, const char* expression) {
  ++g_calls;
  g_file = file;
  g_expression = expression;
  std::longjmp(g_escape, 1);
}

// Objects big enough to stay off the stack.
hqp::HqpSolver<double, 4, 3, 4, 4> g_solver;
model::Model<double, model::robots::Quadruped> g_model;

}  // namespace

TEST_GROUP(Assert){void setup() override{g_calls = 0;
g_file = nullptr;
g_expression = nullptr;
set_assert_handler(&record_and_escape);
}
void teardown() override { set_assert_handler(nullptr); }
}
;

#if HQPCTL_ASSERT_ENABLED

// Runs `call`; true when it reached the handler (and was left by longjmp) with `expected` in
// the failing expression and a file name ending in `file`.
#define CAUGHT(call, file, expected)                                           \
  [&]() {                                                                      \
    g_calls = 0;                                                               \
    if (setjmp(g_escape) == 0) {                                               \
      call;                                                                    \
      return false;                                                            \
    }                                                                          \
    const std::size_t n = std::strlen(g_file), m = std::strlen(file);          \
    return g_calls == 1 && n >= m && std::strcmp(g_file + n - m, file) == 0 && \
           std::strstr(g_expression, expected) != nullptr;                     \
  }()

// CHECK of CAUGHT(...) would pass the lambda's commas to CppUTest's CHECK macro as arguments.
#define CHECK_CAUGHT(call, file, expected)             \
  do {                                                 \
    const bool caught_ = CAUGHT(call, file, expected); \
    CHECK_TEXT(caught_, #call);                        \
  } while (0)

TEST(Assert, SupervisorJointIndexOutOfRangeIsCaught) {
  static hal::Supervisor<4> sup(2);
  LONGS_EQUAL(2, sup.joints());
  (void)sup.joint(1);  // in range: no call
  LONGS_EQUAL(0, g_calls);
  CHECK_CAUGHT((void)sup.joint(2), "hal/supervision/supervisor.h", "i < count_");
  CHECK_CAUGHT((void)sup.feedback_limits(3), "hal/supervision/supervisor.h", "i < count_");
}

TEST(Assert, SupervisorCapacityExceededIsCaught) {
  CHECK_CAUGHT(hal::Supervisor<2> sup(3), "hal/supervision/supervisor.h", "count <= capacity");
}

TEST(Assert, HqpLevelIndexOutOfRangeIsCaught) {
  (void)g_solver.level(2);  // the last level of the capacity
  LONGS_EQUAL(0, g_calls);
  CHECK_CAUGHT((void)g_solver.level(3), "core/hqp/hqp_core.h", "p < w_.nl_max");
  CHECK_CAUGHT((void)g_solver.level(-1), "core/hqp/hqp_core.h", "p >= 0");
}

TEST(Assert, ModelNodeIndexOutOfRangeIsCaught) {
  (void)g_model.node(model::robots::Quadruped::kNumNodes - 1);
  LONGS_EQUAL(0, g_calls);
  CHECK_CAUGHT((void)g_model.node(model::robots::Quadruped::kNumNodes), "core/model/model.h", "i < kNumNodes");
  CHECK_CAUGHT((void)g_model.frame(-1), "core/model/model.h", "i >= 0");
}

#else

TEST(Assert, ChecksAreCompiledOutAndDoNotEvaluateTheCondition) {
  int evaluated = 0;
  HQPCTL_ASSERT(++evaluated < 0);
  LONGS_EQUAL(0, evaluated);
  LONGS_EQUAL(0, g_calls);
}

#endif

// The handler mechanism itself, in every build: assert_failed goes to the installed handler.
TEST(Assert, FailureReachesTheInstalledHandler) {
  if (setjmp(g_escape) == 0) {
    assert_failed("some/file.h", 12, "x < n");
    FAIL("the handler did not run");
  }
  LONGS_EQUAL(1, g_calls);
  STRCMP_EQUAL("some/file.h", g_file);
  STRCMP_EQUAL("x < n", g_expression);
  CHECK(assert_handler() == &record_and_escape);
}
