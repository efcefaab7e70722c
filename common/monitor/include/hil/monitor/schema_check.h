#pragma once
/// @file schema_check.h
/// A small JSON Schema (draft 2020-12 subset) validator, enough for
/// schema/snapshot.schema.json: type (one or a list), required, properties,
/// additionalProperties (bool or schema), items, enum, const, minimum,
/// $ref to "#/$defs/NAME". Unknown keywords are ignored ($schema, title,
/// description, $id ...). Used by the tests (and `hil monitor
/// --check-schema`) without any dependency.

#include <string>
#include <vector>

#include "hil/monitor/monitor.h"

namespace hil::monitor {

/// Where the snapshot schema is in the source tree.
inline constexpr const char* kSchemaFile = HIL_MONITOR_SCHEMA_FILE;

/// Every violation of `schema` by `doc`, each as "<json pointer>: why". Empty: valid.
std::vector<std::string> validate_schema(const Json& schema, const Json& doc);

/// Reads and parses a JSON file. @throws std::runtime_error naming the file
Json read_json_file(const std::string& path);

}  // namespace hil::monitor
