# The quadric math of glsl/quadric/quadric.glsl on the GPU against a double-precision CPU oracle.
qtrace_add_test(test_quadric quadric_math_test.cpp)

