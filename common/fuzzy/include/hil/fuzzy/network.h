#pragma once
/// @file network.h
/// Recurrent interval type-2 fuzzy neural network (IT2FNN), eq. (11)-(14), and
/// its type-1 twin, multi-input multi-output with one shared antecedent layer.
///
/// ## Structure
///
/// Inputs: `n_external` external values followed by the recurrent inputs, the
/// network's own previous outputs y_k(t-1) for the output indices listed in
/// `recurrent_outputs` (eq. 12 sums over n+1 inputs: the "+1" is the fed-back
/// output of the single-output network in the paper). The choice of which
/// outputs are fed back is configuration; the tuner default feeds back all K
/// outputs. This class only evaluates a given input vector: the caller (the
/// GainTuner, or a training data set built by teacher forcing) supplies the
/// previous outputs in the recurrent slots. Each raw input x_j is normalised
/// first: u_j = (x_j - offset_j) / scale_j.
///
/// Layer 1, eq. (11): per input j and rule i an uncertain-mean Gaussian with
/// centres c1_ji <= c2_ji and width sigma_ji (membership.h). The paper has one
/// sigma_i per rule; we use one per input AND rule, because the inputs have
/// different physical scales and spreads even after normalisation. The paper's
/// form is the special case of equal sigmas down a column.
///
/// Layer 2, eq. (12): rule firing interval
///   f_upper_i = exp(-sum_j distance_upper(u_j)/sigma_ji^2),
///   f_lower_i = exp(-sum_j distance_lower(u_j)/sigma_ji^2),  f_lower_i <= f_upper_i.
///
/// Layer 3, eq. (13): per rule i and output k an interval consequent
/// [cw1_ik, cw2_ik] and a spread sigma_w_ik > 0 that scales the firing
/// strengths: the rule's weight interval is [f_lower_i, f_upper_i] * sigma_w_ik.
/// Type reduction (Karnik–Mendel or its equal-result variants, type_reduction.h)
/// gives y_l,k over the left endpoints cw1 and y_r,k over the right endpoints
/// cw2. (The printed eq. (13) pairs c_w^2 with the upper firing in y_l and c_w^1
/// in y_r; that mixes the endpoints and does not give y_l <= y_r. We implement
/// the standard KM centroid, which is what the text around it describes.)
///
/// Output, eq. (14): y_k = (y_l,k + y_r,k) / 2.
///
/// ## Type-1 twin
///
/// `FuzzyType::type1` keeps c1 == c2 and cw1 == cw2 (both stored, kept equal by
/// projection, gradients of each pair summed into both slots). The same code
/// then computes f_lower == f_upper and y_l == y_r: a crisp zero-order TSK /
/// normalised RBF network y_k = sum_i f_i sigma_w_ik cw_ik / sum_i f_i sigma_w_ik.
///
/// ## Parameters (flat vector, see ParamKind and param_index)
///
/// | kind    | shape          | unit                        | valid range          |
/// |---------|----------------|-----------------------------|----------------------|
/// | c1, c2  | inputs x rules | normalised input            | finite, c1 <= c2     |
/// | sigma   | inputs x rules | normalised input            | >= limits.sigma_min  |
/// | cw1,cw2 | rules x outputs| network output (pre-gain)   | finite, cw1 <= cw2   |
/// | sigma_w | rules x outputs| dimensionless rule weight   | >= limits.sigma_w_min|
///
/// Matrices are column-major: antecedent column i holds rule i's values for all
/// inputs; consequent column k holds every rule's value for output k.
///
/// ## Numerics
///
/// Firing strengths are formed in the log domain and shifted by the smallest
/// lower-firing exponent before exp(): y_l and y_r are ratios, invariant to a
/// common scale of all weights, so the shift changes nothing but keeps at
/// least one lower weight equal to sigma_w (never a 0/0 for inputs far from
/// every rule). The upper/lower ratio of a single rule is capped at
/// exp(kMaxLogRatio) to stay finite; that cap is only reached for absurdly wide
/// footprints and then the capped weight is treated as a constant in the gradient.
///
/// ## Gradients
///
/// accumulate_gradient() returns d(sum_k g_k y_k)/d theta for the last
/// evaluate(), analytically, with the switch points known: with L fixed,
/// dy_l/dcw1_i = w_i/D and dy_l/dw_i = (cw1_i - y_l)/D (D = sum of the active
/// weights), and likewise for y_r. Switch points are piecewise constant and y_l
/// is continuous across a switch with a zero derivative for the element that
/// changes side, so this is the exact gradient almost everywhere. The recurrent
/// inputs are treated as fixed inputs (truncated back-propagation through time,
/// one step): their dependence on earlier parameters is ignored.
///
/// ## Real-time
///
/// All buffers are sized in the constructor. evaluate(), accumulate_gradient(),
/// apply_step() and project() allocate nothing, never throw, never log.
/// The object is not thread-safe (it keeps the last forward pass).

#include <Eigen/Core>

#include <cstddef>
#include <vector>

#include "hil/fuzzy/problem.h"
#include "hil/fuzzy/type_reduction.h"

namespace hil::fuzzy {

/// Interval type-2 network or its crisp type-1 twin (same code path).
enum class FuzzyType { type1, type2 };

[[nodiscard]] const char* to_string(FuzzyType type) noexcept;

/// Sizes and wiring of the network.
struct NetworkShape {
  std::size_t n_external = 0;  ///< external inputs n (>= 0; n + recurrent >= 1)
  std::size_t n_outputs = 1;   ///< outputs K (>= 1)
  std::size_t n_rules = 9;     ///< rules / neurons m (>= 1; the tests use 9, 25, 49)
  /// Output indices fed back as inputs, in input order after the external ones
  /// (each < n_outputs, no duplicates). Empty: a non-recurrent network.
  std::vector<std::size_t> recurrent_outputs;
  FuzzyType type = FuzzyType::type2;

  [[nodiscard]] std::size_t n_inputs() const noexcept { return n_external + recurrent_outputs.size(); }
  /// Every problem, keys prefixed with `prefix` (e.g. "shape.").
  [[nodiscard]] std::vector<Problem> validate(const std::string& prefix = "shape.") const;
};

/// Affine input normalisation u = (x - offset) / scale, one entry per network input
/// (external and recurrent). Units: those of each raw input; scale > 0, finite.
struct InputNormalisation {
  Eigen::VectorXd offset;
  Eigen::VectorXd scale;

  /// offset 0, scale 1 for n inputs.
  [[nodiscard]] static InputNormalisation identity(std::size_t n);
  [[nodiscard]] std::vector<Problem> validate(std::size_t n_inputs,
                                              const std::string& prefix = "normalisation.") const;
};

/// Floors that projection enforces after every training step.
struct ProjectionLimits {
  double sigma_min = 1e-3;    ///< smallest MF width, normalised input units (> 0)
  double sigma_w_min = 1e-3;  ///< smallest consequent spread (> 0)
  [[nodiscard]] std::vector<Problem> validate(const std::string& prefix = "limits.") const;
};

/// Everything needed to build a Network (its parameters are set separately).
struct NetworkConfig {
  NetworkShape shape;
  InputNormalisation normalisation;  ///< empty vectors mean identity
  ProjectionLimits limits;
  /// All reducers give the same result. bench_fuzzy on the 2-core target: EIASC
  /// is fastest at 9 rules, EKM at 49; both beat KM by 1.4-2.6x.
  Reducer reducer = Reducer::eiasc;
  [[nodiscard]] std::vector<Problem> validate() const;
};

/// The parameter blocks of the flat parameter vector, in storage order.
enum class ParamKind { c1 = 0, c2, sigma, cw1, cw2, sigma_w };
inline constexpr int kParamKindCount = 6;

class Network {
 public:
  /// Largest log ratio f_upper/f_lower of one rule, see "Numerics".
  static constexpr double kMaxLogRatio = 600.0;

  /// Builds the network with neutral parameters (c1 = c2 = 0, sigma = 1,
  /// cw1 = cw2 = 0, sigma_w = 1). Allocates every buffer.
  /// @throws std::invalid_argument listing every problem of `config`.
  explicit Network(NetworkConfig config);

  // ------------------------------------------------------------ shape
  [[nodiscard]] const NetworkConfig& config() const noexcept { return config_; }
  [[nodiscard]] const NetworkShape& shape() const noexcept { return config_.shape; }
  [[nodiscard]] bool is_type1() const noexcept { return config_.shape.type == FuzzyType::type1; }
  [[nodiscard]] Eigen::Index n_inputs() const noexcept { return n_in_; }
  [[nodiscard]] Eigen::Index n_rules() const noexcept { return n_rules_; }
  [[nodiscard]] Eigen::Index n_outputs() const noexcept { return n_out_; }
  [[nodiscard]] Eigen::Index n_parameters() const noexcept { return theta_.size(); }

  // ------------------------------------------------------------ parameters
  /// Start of a block in the flat vector.
  [[nodiscard]] Eigen::Index param_offset(ParamKind kind) const noexcept;
  /// Number of entries of a block.
  [[nodiscard]] Eigen::Index param_count(ParamKind kind) const noexcept;
  /// Flat index of one entry. Antecedents (c1, c2, sigma): row = input j,
  /// col = rule i. Consequents (cw1, cw2, sigma_w): row = rule i, col = output k.
  [[nodiscard]] Eigen::Index param_index(ParamKind kind, Eigen::Index row, Eigen::Index col) const noexcept;
  /// Read-only matrix view of one block.
  [[nodiscard]] Eigen::Map<const Eigen::MatrixXd> block(ParamKind kind) const noexcept;
  [[nodiscard]] const Eigen::VectorXd& parameters() const noexcept { return theta_; }

  /// Every problem of a candidate parameter vector (size, finiteness, c1 <= c2,
  /// cw1 <= cw2, the floors, and c1 == c2, cw1 == cw2 for type 1).
  [[nodiscard]] std::vector<Problem> check_parameters(const Eigen::Ref<const Eigen::VectorXd>& theta) const;
  /// Replaces all parameters. @throws std::invalid_argument if check_parameters finds anything.
  void set_parameters(const Eigen::Ref<const Eigen::VectorXd>& theta);
  /// theta += delta, then projection onto the valid set. Real-time safe.
  void apply_step(const Eigen::Ref<const Eigen::VectorXd>& delta) noexcept;
  /// Projects a candidate vector onto the valid set in place: c1 > c2 (or
  /// cw1 > cw2) -> both to their midpoint; sigma, sigma_w raised to their floors;
  /// type 1: each pair set to its midpoint. Non-finite entries are not repaired.
  void project(Eigen::Ref<Eigen::VectorXd> theta) const noexcept;

  [[nodiscard]] Reducer reducer() const noexcept { return config_.reducer; }
  void set_reducer(Reducer reducer) noexcept { config_.reducer = reducer; }

  // ------------------------------------------------------------ evaluation
  /// One forward pass on n_inputs() raw inputs (external, then recurrent).
  /// Returns the K outputs y_k, eq. (14). Real-time safe.
  const Eigen::VectorXd& evaluate(const double* raw_inputs) noexcept;
  const Eigen::VectorXd& evaluate(const Eigen::Ref<const Eigen::VectorXd>& raw_inputs) noexcept;

  // Results of the last evaluate():
  [[nodiscard]] const Eigen::VectorXd& output() const noexcept { return y_; }
  [[nodiscard]] double y_left(Eigen::Index k) const noexcept { return y_l_(k); }
  [[nodiscard]] double y_right(Eigen::Index k) const noexcept { return y_r_(k); }
  /// Switch point L of output k: the L rules with the smallest cw1 take their
  /// upper firing in y_l (type_reduction.h convention). Order: left_rule_order().
  [[nodiscard]] Eigen::Index switch_left(Eigen::Index k) const noexcept { return switch_l_(k); }
  /// Switch point R of output k: the R rules with the smallest cw2 take their lower firing in y_r.
  [[nodiscard]] Eigen::Index switch_right(Eigen::Index k) const noexcept { return switch_r_(k); }
  /// Rule index at sorted position p of output k for y_l (ascending cw1) and y_r (ascending cw2).
  [[nodiscard]] Eigen::Index left_rule_order(Eigen::Index p, Eigen::Index k) const noexcept { return order_l_(p, k); }
  [[nodiscard]] Eigen::Index right_rule_order(Eigen::Index p, Eigen::Index k) const noexcept { return order_r_(p, k); }
  /// Normalised inputs u of the last pass.
  [[nodiscard]] const Eigen::VectorXd& normalised_input() const noexcept { return u_; }
  /// Firing strengths of the last pass, divided by the common factor
  /// exp(-log_firing_shift()) (see "Numerics"); true f = shown * exp(-shift).
  [[nodiscard]] const Eigen::VectorXd& upper_firing() const noexcept { return f_upper_; }
  [[nodiscard]] const Eigen::VectorXd& lower_firing() const noexcept { return f_lower_; }
  [[nodiscard]] double log_firing_shift() const noexcept { return shift_; }

  // ------------------------------------------------------------ gradient
  /// True after evaluate() until the parameters change (set_parameters,
  /// apply_step): the cached forward pass (switch points, sort order, firing)
  /// then no longer belongs to the parameters.
  [[nodiscard]] bool has_forward_pass() const noexcept { return forward_valid_; }
  /// grad += d(sum_k dJ_dy(k) * y_k) / d theta at the last evaluate()
  /// (a vector-Jacobian product; dJ_dy has K entries, grad n_parameters()).
  /// For type 1 each pair (c1, c2), (cw1, cw2) receives the total derivative of
  /// the tied parameter in both slots. Returns false and leaves grad untouched
  /// when !has_forward_pass(). Real-time safe.
  bool accumulate_gradient(const Eigen::Ref<const Eigen::VectorXd>& dJ_dy,
                           Eigen::Ref<Eigen::VectorXd> grad) const noexcept;

 private:
  void refresh_derived() noexcept;  // caches that depend on theta only
  void sort_orders() noexcept;

  NetworkConfig config_;
  Eigen::Index n_in_ = 0;
  Eigen::Index n_rules_ = 0;
  Eigen::Index n_out_ = 0;
  Eigen::Index off_[kParamKindCount] = {};

  Eigen::VectorXd theta_;

  // Derived from theta (refresh_derived).
  Eigen::VectorXd inv_scale_;   // 1/scale per input
  Eigen::MatrixXd inv_sig2_;    // 1/sigma^2, inputs x rules
  Eigen::MatrixXi order_l_;     // rules x outputs: rule at sorted position for cw1
  Eigen::MatrixXi order_r_;     // ... for cw2
  Eigen::MatrixXd y_sorted_l_;  // cw1 in sorted order, rules x outputs
  Eigen::MatrixXd y_sorted_r_;
  Eigen::MatrixXd sw_sorted_l_;  // sigma_w in the same order
  Eigen::MatrixXd sw_sorted_r_;

  // Forward cache (evaluate).
  Eigen::VectorXd u_;
  Eigen::VectorXd e_upper_;  // summed exponents per rule
  Eigen::VectorXd e_lower_;
  Eigen::VectorXd f_upper_;  // shifted firing
  Eigen::VectorXd f_lower_;
  std::vector<unsigned char> upper_capped_;  // 1 where the ratio cap applied
  double shift_ = 0.0;
  bool forward_valid_ = false;
  Eigen::VectorXd w_lo_;  // scratch: sorted weights of one output
  Eigen::VectorXd w_hi_;
  Eigen::VectorXd y_;
  Eigen::VectorXd y_l_;
  Eigen::VectorXd y_r_;
  Eigen::VectorXi switch_l_;
  Eigen::VectorXi switch_r_;

  // Gradient scratch: -dJ/d(exponent) per rule.
  mutable Eigen::VectorXd a_upper_;
  mutable Eigen::VectorXd a_lower_;
};

}  // namespace hil::fuzzy
