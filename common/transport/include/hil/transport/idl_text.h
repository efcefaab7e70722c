#pragma once
/// @file idl_text.h
/// The IDL source of every rig type, embedded at build configuration time
/// from idl/*.idl, so a recorder can store each topic's schema.

#include <span>
#include <string_view>

namespace hil::transport {

/// IDL text of the file defining `type_name` ("hil_idl::PlantState", or the
/// bare "PlantState"), as written (with its #include lines). Empty if unknown.
std::string_view idl_text_for(std::string_view type_name) noexcept;

/// Self-contained IDL of `type_name`: every included file first (once), then
/// the type's own file, #include lines commented out (e.g. an MCAP `omgidl`
/// schema). Empty if unknown.
std::string_view resolved_idl_text_for(std::string_view type_name) noexcept;

/// Registered type names that have an IDL text ("hil_idl::FrameStamp", ...).
std::span<const std::string_view> idl_type_names() noexcept;

}  // namespace hil::transport
