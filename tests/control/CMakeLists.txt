# hil_control against independent expectations (own RK4 ideal-actuator car, the
# real QuarterCarPlant, derived bounds). test_no_alloc.cpp replaces the global
# operator new of this binary with a counting one (harmless to the other tests).
hil_add_gtest(NAME test_control
              SOURCES test_force_loop.cpp test_valve_loop.cpp test_closed_loop.cpp test_gains.cpp
                      test_bypass_blend.cpp test_body_reference.cpp
                      test_no_alloc.cpp
              LIBS hil_control hil_model)
