#pragma once
// The humanoid passivity-controller part of wbc_bench (passivity_bench.cpp).
void run_passivity_bench(int steps, bool with_float);
