#pragma once
/// @file weights_io.h
/// Save / load a trained tuner as JSON (the only I/O in hil_fuzzy).
///
/// ## File format, version 1
///
///     {
///       "format": "hil_fuzzy_weights",
///       "format_version": 1,
///       "type": "type2",                       // or "type1"
///       "reducer": "eiasc",                    // "km" | "ekm" | "eiasc"
///       "shape": {
///         "n_external": 3,                     // external inputs n
///         "n_outputs": 5,                      // 5 (λ1..λ5) or 9 (+ eps/phi of both loops)
///         "n_rules": 9,
///         "recurrent_outputs": [0, 1, 2, 3, 4] // outputs fed back, in input order after the externals
///       },
///       "normalisation": {                     // u_j = (x_j - offset_j) / scale_j, n_external + #recurrent entries
///         "offset": [...], "scale": [...]      // scale > 0
///       },
///       "limits": { "sigma_min": 0.001, "sigma_w_min": 0.001 },
///       "gain_ranges": {                       // all nine, see gains.h
///         "lambda1": { "lo": 0.1, "hi": 200, "scale": "log" }, ...  "phi_valve": {...}
///       },
///       "base_gains": {                        // untuned gains and the recurrent reset point
///         "lambda1": 1, ..., "phi_valve": 0.3
///       },
///       "antecedents": {                       // [input j][rule i], normalised input units
///         "c1": [[...n_rules], ...n_inputs], "c2": [...], "sigma": [...]
///       },
///       "consequents": {                       // [rule i][output k], network output units
///         "cw1": [[...n_outputs], ...n_rules], "cw2": [...], "sigma_w": [...]
///       }
///     }
///
/// Numbers are written with round-trip precision, so save -> load reproduces
/// outputs bit for bit. Loading validates everything and throws
/// std::invalid_argument whose message names the offending field (dotted
/// path with indices, e.g. "antecedents.c1[2][5]"): missing or unknown keys,
/// wrong JSON types, wrong version, wrong array shapes, non-finite numbers,
/// c1 > c2, cw1 > cw2, sigma or sigma_w <= 0 (or below the limits), type-1
/// files with c1 != c2 or cw1 != cw2, bad gain ranges or base gains.

#include <string>
#include <string_view>

#include "hil/core/signals.h"
#include "hil/fuzzy/gains.h"
#include "hil/fuzzy/network.h"

namespace hil::fuzzy {

inline constexpr int kWeightsFormatVersion = 1;
inline constexpr const char* kWeightsFormatName = "hil_fuzzy_weights";

/// Everything a weights file holds.
struct WeightsFile {
  Network network;
  GainRanges gain_ranges;
  hil::Gains base_gains;
};

/// JSON text of a weights file (2-space indented).
[[nodiscard]] std::string weights_to_json(const Network& net, const GainRanges& ranges, const hil::Gains& base);
/// Parses and validates JSON text. @throws std::invalid_argument naming the field.
[[nodiscard]] WeightsFile weights_from_json(std::string_view text);

/// Writes the file. @throws std::invalid_argument if the path cannot be written.
void save_weights(const std::string& path, const Network& net, const GainRanges& ranges, const hil::Gains& base);
/// Reads and validates a file. @throws std::invalid_argument (path or field in the message).
[[nodiscard]] WeightsFile load_weights(const std::string& path);

}  // namespace hil::fuzzy
