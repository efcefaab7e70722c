# Quarter car, servo valve, play element, hydraulic actuator, sensors (no I/O, no DDS).
add_library(hil_model
  src/plant_params.cpp
  src/quarter_car_plant.cpp
  src/sensor_model.cpp
  src/sensor_faults.cpp
  src/actuator_faults.cpp)
hil_target_defaults(hil_model)
target_include_directories(hil_model PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(hil_model PUBLIC hil_core hil_road Eigen3::Eigen)
# The integrator's inner loop (bench_sim, issue 2): GCC's SLP vectoriser packs
# pairs of states into one register and unpacks them again on the serial chain
# (passive 3.65 -> 3.10 ms per simulated 7 s without it, side by side), and
# sqrt need not set errno (nothing reads it). Neither changes a result.
# No contraction: the loop's AVX-512 compilation may use FMA, which would round
# mul+add once instead of twice and give other bits than the baseline loop.
# -O3 (the build's -O2 elsewhere): +2 % plant alone, +1.8 % open-loop, paired;
# the same bits (no -ffast-math, no vectorising).
set_source_files_properties(src/quarter_car_plant.cpp PROPERTIES COMPILE_OPTIONS
  "-O3;-fno-tree-vectorize;-fno-math-errno;-ffp-contract=off")
