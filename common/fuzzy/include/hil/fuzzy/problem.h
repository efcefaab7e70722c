#pragma once
/// @file problem.h
/// One configuration problem, as every `validate()` of hil_fuzzy reports it.
///
/// Configuration code collects all problems before refusing to start, so the
/// user fixes a file in one pass instead of one error per run.

#include <string>
#include <vector>

#include "hil/core/problems.h"

namespace hil::fuzzy {

/// A rejected setting (key, offending value, why): the project-wide type.
using Problem = ::hil::Problem;

/// Joins problems into one message ("key = value: why; ...") for an exception.
std::string describe(const std::vector<Problem>& problems);

}  // namespace hil::fuzzy
