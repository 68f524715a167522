// The validator's verdict on a frame's trail hypothesis against the obstacles seen in 3-D.
// frames.jsonl writes its name ("validation": {"status"}; docs/conventions.md).
#pragma once

#include <optional>
#include <string_view>

namespace trailscope {

enum class ValidationStatus {
  kOk,           // a fresh obstacle mask, and the hypothesis does not conflict with it
  kCompromised,  // a fresh obstacle mask, and too much of the hypothesis lies on obstacles
  kNo3d,         // no obstacle mask, or a stale one: nothing to validate against
};

// "ok", "compromised", "no_3d": the names frames.jsonl uses.
inline const char* ToString(ValidationStatus status) {
  switch (status) {
    case ValidationStatus::kOk:
      return "ok";
    case ValidationStatus::kCompromised:
      return "compromised";
    case ValidationStatus::kNo3d:
      return "no_3d";
  }
  return "?";
}

// The inverse of ToString; any other text gives std::nullopt.
inline std::optional<ValidationStatus> ParseValidationStatus(std::string_view text) {
  if (text == "ok") return ValidationStatus::kOk;
  if (text == "compromised") return ValidationStatus::kCompromised;
  if (text == "no_3d") return ValidationStatus::kNo3d;
  return std::nullopt;
}

}  // namespace trailscope
