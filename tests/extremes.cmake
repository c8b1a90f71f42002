# Numerical stability at the extremes (issue 6): whole frames at the edges of every input
# (GL), and a CPU model of the blur shader's arithmetic in fp16 that shows where highp is
# required.
skin_add_test(test_fp16_model SOURCES test_fp16_model.cpp LIBS skin_render)
skin_add_test(test_extremes GL SOURCES test_extremes.cpp LIBS skin_render)
