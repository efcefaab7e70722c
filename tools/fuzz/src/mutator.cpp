#include "hil/fuzz/mutator.h"

#include <algorithm>
#include <cctype>
#include <set>
#include <utility>

namespace hil::fuzz {

Mutator::Mutator(std::uint64_t seed, std::vector<std::string> dictionary)
    : rng_(seed), dictionary_(std::move(dictionary)) {
  if (dictionary_.empty()) dictionary_.push_back("0");
}

std::size_t Mutator::below(std::size_t n) { return static_cast<std::size_t>(rng_() % n); }

std::string Mutator::mutate(const std::string& input, const std::string& other) {
  std::string s = input;
  const std::size_t edits = 1 + below(4);
  for (std::size_t k = 0; k < edits; ++k) edit(s, other);
  return s;
}

void Mutator::edit(std::string& s, const std::string& other) {
  const std::size_t n = s.size();
  switch (below(10)) {
    case 0:  // flip a bit
      if (n > 0) s[below(n)] = static_cast<char>(s[below(n)] ^ (1 << below(8)));
      break;
    case 1:  // set a byte
      if (n > 0) s[below(n)] = static_cast<char>(below(256));
      break;
    case 2: {  // delete a range
      if (n == 0) break;
      const std::size_t at = below(n);
      s.erase(at, 1 + below(std::min<std::size_t>(16, n - at)));
      break;
    }
    case 3: {  // duplicate a range elsewhere
      if (n == 0) break;
      const std::size_t from = below(n);
      const std::string piece = s.substr(from, 1 + below(std::min<std::size_t>(64, n - from)));
      s.insert(below(n + 1), piece);
      break;
    }
    case 4:  // insert a dictionary token
      s.insert(below(n + 1), dictionary_[below(dictionary_.size())]);
      break;
    case 5: {  // replace a word (a value, a key) by a dictionary token
      if (n == 0) break;
      std::size_t at = below(n);
      auto word = [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.' || c == '-' || c == '+'; };
      while (at < n && !word(s[at])) ++at;
      std::size_t end = at;
      while (end < n && word(s[end])) ++end;
      if (at < n) s.replace(at, end - at, dictionary_[below(dictionary_.size())]);
      break;
    }
    case 6:  // truncate
      if (n > 0) s.resize(below(n));
      break;
    case 7:  // splice: a head of this input, a tail of the other
      if (!other.empty()) s = s.substr(0, below(n + 1)) + other.substr(below(other.size()));
      break;
    case 8: {  // swap two lines
      std::vector<std::string> lines;
      std::size_t start = 0;
      for (std::size_t i = 0; i <= n; ++i) {
        if (i == n || s[i] == '\n') {
          lines.push_back(s.substr(start, i - start));
          start = i + 1;
        }
      }
      if (lines.size() < 2) break;
      std::swap(lines[below(lines.size())], lines[below(lines.size())]);
      std::string out;
      for (std::size_t i = 0; i < lines.size(); ++i) out += lines[i] + (i + 1 < lines.size() ? "\n" : "");
      s = std::move(out);
      break;
    }
    default: {  // overwrite 1, 2, 4 or 8 bytes with an edge value (binary formats)
      static const std::uint64_t kEdges[] = {0, 1, 0x7f, 0x80, 0xff, 0x7fff, 0xffff, 0x7fffffff, 0xffffffff,
                                             0x8000000000000000ULL, ~0ULL};
      if (n == 0) break;
      const std::size_t width = std::size_t{1} << below(4);
      const std::uint64_t v = kEdges[below(std::size(kEdges))];
      const std::size_t at = below(n);
      for (std::size_t i = 0; i < width && at + i < n; ++i) s[at + i] = static_cast<char>((v >> (8 * i)) & 0xff);
      break;
    }
  }
}

std::vector<std::string> Mutator::yaml_dictionary() {
  return {"nan", ".nan", ".inf", "-.inf", "1e308", "1.8e308", "-1e308", "4.9e-324", "1e-300", "-0", "0", "-1",
          "1e12", "1e-12", "2147483648", "-2147483649", "18446744073709551616", "-9223372036854775809", "0x7f",
          "true", "false", "~", "null", "''", "\"\"", "[]", "{}", "[1, 2]", "{a: 1}", "&a ", "*a", "<<: *a",
          "!!binary ", "!!str ", "!!float ", "!!map ", "---\n", "...\n", "\t", "\n  ", ": ", "- ", "# ", "\"",
          "'", "|\n", ">\n", "? ", "%YAML 1.2\n", "\xff\xfe", std::string(1, '\0'), "\r\n", "\\u0000",
          "/dev/null", "/", "..", "x.yaml"};
}

std::vector<std::string> Mutator::keys_of(const std::vector<std::string>& texts) {
  std::set<std::string> keys;
  for (const auto& t : texts) {
    std::size_t line = 0;
    while (line < t.size()) {
      std::size_t end = t.find('\n', line);
      if (end == std::string::npos) end = t.size();
      std::size_t a = line;
      while (a < end && (t[a] == ' ' || t[a] == '-')) ++a;
      std::size_t b = a;
      while (b < end && (std::isalnum(static_cast<unsigned char>(t[b])) || t[b] == '_')) ++b;
      if (b > a && b < end && t[b] == ':' && (b + 1 == end || t[b + 1] == ' ')) keys.insert(t.substr(a, b - a) + ": ");
      line = end + 1;
    }
  }
  return {keys.begin(), keys.end()};
}

}  // namespace hil::fuzz
