#pragma once
// The humanoid inverse-dynamics HQP part of wbc_bench (id_hqp_bench.cpp).
void run_id_hqp_bench(int steps, bool with_float);
