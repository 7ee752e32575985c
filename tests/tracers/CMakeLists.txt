# Tracer tests. test_analytic is CPU-only: the closed-form intersector and camera helper of
# tests/support/analytic.hpp that the GPU tracer tests compare against.
qtrace_add_test(test_analytic analytic_test.cpp)
