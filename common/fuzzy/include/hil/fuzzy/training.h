#pragma once
/// @file training.h
/// Learning machinery for the network: seeded initialisation, offline gradient
/// descent (plain and Adam) on collected data, and one bounded online step.
///
/// The paper trains by gradient descent, "offline on collected data first
/// (nominal and deliberately perturbed plants), then online" (section 4).
/// The closed loop that produces the data and the online error signal is built
/// elsewhere; this file only turns data / error signals into parameter updates.
///
/// ## Recurrence and data
///
/// A sample's input vector is the full network input: the n external values
/// followed by the recurrent slots. Offline training uses teacher forcing: the
/// recurrent slots hold the previous target (see make_sequence_dataset), and
/// the gradient treats them as fixed inputs (truncated back-propagation, one
/// step), consistent with Network::accumulate_gradient.
///
/// ## Determinism
///
/// Everything is single-threaded and seeded. Shuffling is our own
/// Fisher–Yates over std::mt19937_64 with an unbiased rejection draw (not
/// std::shuffle / std::uniform_int_distribution, whose output is
/// implementation-defined), so the same seed gives bit-identical results with
/// any standard library on the same floating-point hardware.

#include <Eigen/Core>

#include <cstdint>
#include <random>
#include <vector>

#include "hil/fuzzy/network.h"
#include "hil/fuzzy/problem.h"

namespace hil::fuzzy {

/// The project's default seed for every seeded step of hil_fuzzy (ASCII "hilfuzzy").
inline constexpr std::uint64_t kDefaultSeed = 0x68696c66757a7a79ULL;

// ------------------------------------------------------------------ random helpers

/// Uniform double in [0, 1) from the top 53 bits of one draw (portable).
[[nodiscard]] double uniform01(std::mt19937_64& rng) noexcept;
/// Uniform integer in [0, n) by rejection (portable, unbiased). n >= 1.
[[nodiscard]] std::uint64_t uniform_index(std::mt19937_64& rng, std::uint64_t n) noexcept;
/// In-place Fisher–Yates shuffle of the whole vector with uniform_index.
void shuffle_indices(std::vector<Eigen::Index>& idx, std::mt19937_64& rng) noexcept;

// ------------------------------------------------------------------ initialisation

/// Seeded random initialisation. Centres are spread over the normalised input
/// box [-centre_range, centre_range]^n: on a full grid when n_rules == g^n_inputs
/// (g >= 2), otherwise as a Latin hypercube (each input's centres evenly spaced
/// and randomly permuted across rules), so every input's range is covered
/// evenly whatever the rule count. Type-1 networks get a zero footprint.
struct InitOptions {
  std::uint64_t seed = kDefaultSeed;
  double centre_range = 1.0;    ///< half-width of the centre box, normalised input units (> 0)
  double sigma = 0.0;           ///< MF width, normalised units; 0 = automatic (one grid spacing)
  double fou_half_width = 0.1;  ///< (c2 - c1)/2 as a fraction of sigma, type 2 only (>= 0)
  /// Consequent centre per output (K entries, network output units); empty = 0.
  Eigen::VectorXd consequent_centre;
  double consequent_jitter = 0.1;      ///< uniform random offset ± this around the centre (>= 0)
  double consequent_half_width = 0.05; ///< (cw2 - cw1)/2, type 2 only (>= 0)
  double sigma_w = 1.0;                ///< initial consequent spread (> 0)
  [[nodiscard]] std::vector<Problem> validate(const std::string& prefix = "init.") const;
};

/// Overwrites all parameters of `net`. @throws std::invalid_argument on bad options
/// (including a consequent_centre of the wrong size).
void initialise(Network& net, const InitOptions& options);

// ------------------------------------------------------------------ data

/// Column s of `inputs` (n_inputs rows, raw units) maps to column s of
/// `targets` (n_outputs rows, network output units, i.e. before gain mapping).
struct Dataset {
  Eigen::MatrixXd inputs;
  Eigen::MatrixXd targets;
};

/// Builds a teacher-forced data set from a time series: input t is
/// [external(:, t); targets(recurrent_outputs, t-1)], with `initial_output`
/// (K entries) standing in for t = -1. @throws std::invalid_argument on size mismatch.
[[nodiscard]] Dataset make_sequence_dataset(const NetworkShape& shape, const Eigen::MatrixXd& external,
                                            const Eigen::MatrixXd& targets,
                                            const Eigen::VectorXd& initial_output);

/// Mean squared error (1/(S K)) sum (y - t)^2 over the data set.
[[nodiscard]] double mse(Network& net, const Dataset& data);

// ------------------------------------------------------------------ offline

enum class Optimiser { gradient_descent, adam };

struct OfflineOptions {
  Optimiser optimiser = Optimiser::adam;
  double learning_rate = 1e-2;  ///< step size (> 0), parameter units per unit gradient (GD) or per step (Adam)
  std::size_t epochs = 100;     ///< passes over the data (>= 0)
  std::size_t batch_size = 32;  ///< samples per step (>= 1; clipped to the data set size)
  std::uint64_t seed = kDefaultSeed;  ///< shuffling seed
  double beta1 = 0.9;           ///< Adam first-moment decay, [0, 1)
  double beta2 = 0.999;         ///< Adam second-moment decay, [0, 1)
  double adam_epsilon = 1e-8;   ///< Adam denominator guard (> 0)
  [[nodiscard]] std::vector<Problem> validate(const std::string& prefix = "offline.") const;
};

/// Mini-batch training on the MSE loss; every step is projected onto the
/// valid parameter set. Returns the loss history: entry 0 is the loss before
/// training, entry e the loss after epoch e (epochs + 1 entries).
/// @throws std::invalid_argument on bad options or data of the wrong shape.
std::vector<double> train_offline(Network& net, const Dataset& data, const OfflineOptions& options);

// ------------------------------------------------------------------ online

struct OnlineOptions {
  bool enabled = false;         ///< off: step() does nothing
  double learning_rate = 1e-3;  ///< step = -learning_rate * gradient, before the clip (> 0)
  /// Largest change of any single parameter per step (> 0), in that
  /// parameter's units. The whole step is scaled down (direction kept) so that
  /// its largest entry equals max_step; projection cannot make it larger.
  double max_step = 1e-2;
  [[nodiscard]] std::vector<Problem> validate(const std::string& prefix = "online.") const;
};

struct OnlineStepResult {
  bool applied = false;    ///< false when disabled, without a current forward pass, or on a non-finite gradient
  bool clipped = false;    ///< the step was scaled down to max_step
  double max_change = 0.0; ///< largest |change| of a parameter actually applied
};

/// One bounded gradient step per call on a supplied error signal. Buffers are
/// sized for one network shape at construction; step() allocates nothing.
class OnlineTrainer {
 public:
  explicit OnlineTrainer(const Network& net);

  /// dJ_dy: K entries, the derivative of the loss with respect to each network
  /// output for the network's last evaluate() (one step per evaluate: the
  /// step itself invalidates the forward pass). Applies
  /// theta <- project(theta - clip(learning_rate * grad)), which keeps
  /// c1 <= c2, sigma > 0, cw1 <= cw2, sigma_w > 0. Real-time safe.
  OnlineStepResult step(Network& net, const double* dJ_dy, const OnlineOptions& options) noexcept;

 private:
  Eigen::VectorXd grad_;
  Eigen::VectorXd before_;
};

}  // namespace hil::fuzzy
