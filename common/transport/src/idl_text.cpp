#include "hil/transport/idl_text.h"

#include <array>

#include <hil_idl/idl_texts.h>

namespace hil::transport {

namespace {

constexpr auto kTypeNames = [] {
  std::array<std::string_view, hil_idl::meta::kIdlTexts.size()> names{};
  for (std::size_t i = 0; i < names.size(); ++i) names[i] = hil_idl::meta::kIdlTexts[i].type_name;
  return names;
}();

const hil_idl::meta::IdlText* find(std::string_view type_name) noexcept {
  constexpr std::string_view kModule = "hil_idl::";
  for (const auto& e : hil_idl::meta::kIdlTexts) {
    if (e.type_name == type_name || e.type_name.substr(kModule.size()) == type_name) return &e;
  }
  return nullptr;
}

}  // namespace

std::string_view idl_text_for(std::string_view type_name) noexcept {
  const auto* e = find(type_name);
  return e != nullptr ? e->text : std::string_view{};
}

std::string_view resolved_idl_text_for(std::string_view type_name) noexcept {
  const auto* e = find(type_name);
  return e != nullptr ? e->resolved_text : std::string_view{};
}

std::span<const std::string_view> idl_type_names() noexcept { return kTypeNames; }

}  // namespace hil::transport
