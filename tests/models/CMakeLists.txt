gapstiff_add_catch_test(model_tests SOURCES test_void_ratio_functions.cpp test_mixture_laws.cpp
                        LIBS gapstiff::core)
