#pragma once
/// @file mutator.h
/// A seeded byte-level mutator for the input fuzzers (issue 20): the
/// libFuzzer-style edits (bit flips, byte sets, deleted / duplicated /
/// swapped ranges, truncation, splices of two corpus inputs) plus insertion
/// of dictionary tokens, which is what reaches the structure of text formats
/// (YAML keys, anchors, numbers at the edges of double). Deterministic for a
/// seed: a failing input is reproduced by its seed and index.

#include <cstdint>
#include <random>
#include <string>
#include <vector>

namespace hil::fuzz {

class Mutator {
 public:
  Mutator(std::uint64_t seed, std::vector<std::string> dictionary);

  /// One to four random edits of `input`; sometimes spliced with `other`.
  std::string mutate(const std::string& input, const std::string& other);

  /// The YAML tokens every text target starts with (numbers at the edges,
  /// anchors, tags, flow syntax, control bytes).
  static std::vector<std::string> yaml_dictionary();
  /// Every `key:` of the given YAML texts (so edits move real keys around).
  static std::vector<std::string> keys_of(const std::vector<std::string>& texts);

 private:
  std::size_t below(std::size_t n);  ///< uniform in [0, n), n > 0
  void edit(std::string& s, const std::string& other);

  std::mt19937_64 rng_;
  std::vector<std::string> dictionary_;
};

}  // namespace hil::fuzz
