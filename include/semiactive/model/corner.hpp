#pragma once
/// The four corners of the car, always in this order: front-left, front-right, rear-left, rear-right.
#include <array>
#include <string_view>

namespace semiactive::model {

inline constexpr int kCorners = 4;

enum class Corner { fl = 0, fr = 1, rl = 2, rr = 3 };

inline constexpr std::array<std::string_view, kCorners> kCornerNames{"fl", "fr", "rl", "rr"};

inline constexpr bool is_front(int corner) {
  return corner < 2;
}
inline constexpr bool is_left(int corner) {
  return corner % 2 == 0;
}

/// Per-corner values (fl, fr, rl, rr).
using CornerValues = std::array<double, kCorners>;

}  // namespace semiactive::model
