#pragma once
/// @file signals.h
/// The plain values that travel around the rig's loop, one struct per topic.
///
/// These are the contract between the physics/control libraries and the
/// transport: the monolithic simulator passes them by value, the DDS services
/// map them 1:1 to the IDL types in idl/ and back. No DDS, no I/O here.
///
/// Naming: every physical quantity ends in its SI unit (`_m`, `_mps`, `_mps2`,
/// `_n`, `_nps` = N/s, `_nps2` = N/s², `_s`, `_ns`). Symbols follow the paper
/// (z_s body, z_u wheel, z_r road, f_a actuator force, x_sp spool, i_sv valve
/// command, λ1..λ5 surface coefficients).

#include <array>
#include <cstdint>

namespace hil {

/// Identity of the sensor frame a sample derives from. Every sample on every
/// topic carries the stamp of the frame that caused it, so a monitor can
/// measure end-to-end loop latency and the plant can tell a late command
/// (older frame) from a fresh one.
struct FrameStamp {
  std::uint64_t frame_seq = 0;      ///< sequence number of the originating sensor frame (step index k)
  std::int64_t frame_stamp_ns = 0;  ///< when that frame was sampled: wall clock (real-time) or sim time (lockstep)
};

/// Raw sensor channels of the quarter car, in acquisition order.
enum class SensorChannel : std::uint8_t {
  body_disp = 0,   ///< z_s        [m]      (body height sensor)
  body_vel,        ///< ż_s        [m/s]
  body_accel,      ///< z̈_s        [m/s²]   (body accelerometer, x3 of eq. 15)
  wheel_disp,      ///< z_u        [m]
  wheel_vel,       ///< ż_u        [m/s]
  wheel_accel,     ///< z̈_u        [m/s²]   (wheel accelerometer)
  actuator_force,  ///< f_a        [N]      (load cell / ΔP·A_p)
  spool_pos,       ///< x_sp       [m]      (spool LVDT)
};
inline constexpr std::size_t kSensorChannelCount = 8;

/// What the plant's sensors report for one sample instant, in raw acquisition
/// units (value_raw = (value_si + noise - offset) / gain); ingest calibrates.
struct SensorFrame {
  FrameStamp stamp;
  double t_s = 0.0;  ///< scenario time of the sample
  std::array<double, kSensorChannelCount> raw{};
};

/// Calibrated, validated plant state published by ingest, the controllers' input.
struct PlantState {
  FrameStamp stamp;
  double t_s = 0.0;
  double z_s_m = 0.0;
  double dz_s_mps = 0.0;
  double ddz_s_mps2 = 0.0;
  double z_u_m = 0.0;
  double dz_u_mps = 0.0;
  double ddz_u_mps2 = 0.0;
  double f_a_n = 0.0;
  double x_sp_m = 0.0;
  bool valid = true;             ///< false: ingest rejected this frame (controllers hold)
  std::uint32_t reject_mask = 0; ///< bit per SensorChannel that failed a check
};

/// Ground truth of the simulated plant (for recording and metrics, not control).
struct PlantTruth {
  FrameStamp stamp;
  double t_s = 0.0;
  double z_r_m = 0.0;
  double dz_r_mps = 0.0;
  double z_s_m = 0.0;
  double dz_s_mps = 0.0;
  double ddz_s_mps2 = 0.0;
  double z_u_m = 0.0;
  double dz_u_mps = 0.0;
  double ddz_u_mps2 = 0.0;
  double f_a_n = 0.0;
  double x_sp_m = 0.0;
  double x_v_m = 0.0;          ///< spool position after the play element (reaches the orifice)
  double i_sv_applied_m = 0.0; ///< valve command actually applied this step (after hold / safe state)
  double tyre_load_n = 0.0;    ///< dynamic tyre force k_t(z_r - z_u) + b_t(ż_r - ż_u), positive in compression
  double bypass_opening = 0.0; ///< the bypass valve's opening o ∈ [0, 1] (model/plant_params.h, BypassParams)
  /// Bit i: item i of the scenario's `faults:` list (at most 32 items) is
  /// active at t_s (model/sensor_faults.h, actuator_faults.h): the run's fault events.
  std::uint64_t faults_active = 0;
};

/// Road profile under the wheel at one instant.
struct RoadSample {
  FrameStamp stamp;
  double t_s = 0.0;
  double z_r_m = 0.0;
  double dz_r_mps = 0.0;
};

/// Output of the force loop (step 1, eq. 15-24): the desired actuator force.
struct ForceDemand {
  FrameStamp stamp;
  double f_d_n = 0.0;
  double df_d_nps = 0.0;    ///< ḟ_d, the dynamic SMC law (eq. 24 with its sign restored)
  double ddf_d_nps2 = 0.0;  ///< f̈_d, needed by the valve loop (eq. 28)
  double s = 0.0;           ///< force-loop surface s = λ1 z_s + λ2 ż_s + λ3 z̈_s  (eq. 15)
  bool saturated = false;   ///< anti-windup active: f_d held at the force limit
};

/// Output of the valve loop (step 2, eq. 26-33): the valve command.
struct ValveCommand {
  FrameStamp stamp;
  /// Valve command i_sv. Eq. (3) maps it 1:1 onto the steady-state spool
  /// position, so it is expressed in spool metres (a current after the
  /// valve's calibration gain).
  double i_sv_m = 0.0;
  double s_f_nps = 0.0;     ///< valve-loop surface s_f = λ4(ḟ_a-ḟ_d) + λ5(f_a-f_d)  [N/s with λ4=1]
  bool limited = false;     ///< command clipped to the valve's range
  double bypass_cmd = 0.0;  ///< bypass opening commanded, o_cmd ∈ [0, 1] (control/bypass_blend.h)
};

/// Sliding-surface coefficients and reaching-law parameters for both loops.
/// λ1..λ3 define s (eq. 15, Hurwitz iff all > 0), λ4, λ5 define s_f (eq. 26,
/// Hurwitz iff both > 0). ε and φ are per loop (their units differ).
struct Gains {
  std::uint64_t gains_seq = 0;  ///< increments with every new set (tuner output counter)
  FrameStamp stamp;             ///< frame the set was computed from (0 for config gains)
  double lambda1 = 1.0;
  double lambda2 = 6.0;
  double lambda3 = 6.0;
  double lambda4 = 10.0;
  double lambda5 = 0.2;
  double eps_force = 20.0;   ///< η floor of the force loop, units of s per second
  double phi_force = 0.3;    ///< boundary layer of s
  double eps_valve = 20.0;   ///< η floor of the valve loop, units of s_f per second
  double phi_valve = 0.3;    ///< boundary layer of s_f
};

}  // namespace hil
