#pragma once
/// @file param_list.h
/// One member list per parameter struct (docs/design.md, "Parameters").
///
/// A parameter struct lists each of its fields once, next to the members:
///
///     template <class V> static void Fields(V&& v) {
///       v("gamma", &MctsParams::gamma, "", "discount of the UCT statistics per visit", InRange(0, 1, "(]"));
///       ...
///     }
///
/// i.e. (name, member, unit, doc, check). That list drives
///   - validation: ValidateFields(params, "mcts") throws std::invalid_argument
///     naming "mcts.gamma", the allowed range, the value and the unit;
///   - the pybind11 attributes (cpp/bindings/bind_fields.h: doc and unit);
///   - the daemon's config keys "<group>.<name>" (daemon/daemon_config.cc);
///   - the Python config, which discovers the bound attributes.
/// Checks that involve several fields stay in the struct's Validate(), after
/// ValidateFields(). Nested structs (RobotParams::lidar, ...) are not listed:
/// each is a group of its own.

#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace dexplore {

/// What values a field accepts. Numbers: an interval (always finite), or a
/// custom predicate; strings: one of a list; Any(): no restriction.
class Check {
 public:
  enum class Type { kAny, kFinite, kInterval, kOneOf, kCustom, kCustomText };

  Check() = default;
  Type type() const { return type_; }

  /// Human-readable rule, completing "must be ...": "in (0, 1]", ">= 0",
  /// "positive", "finite", "one of ..." ("" for Any()).
  std::string Describe() const {
    switch (type_) {
      case Type::kAny: return "";
      case Type::kFinite: return "finite";
      case Type::kCustom:
      case Type::kCustomText: return what_;
      case Type::kOneOf: return "one of " + what_;
      case Type::kInterval: break;
    }
    const bool no_hi = hi_ == std::numeric_limits<double>::infinity();
    if (no_hi && lo_ == 0.0 && lo_open_) return "positive";
    if (no_hi) return std::string(lo_open_ ? "> " : ">= ") + Num(lo_);
    return std::string("in ") + (lo_open_ ? "(" : "[") + Num(lo_) + ", " + Num(hi_) + (hi_open_ ? ")" : "]");
  }

  bool Accepts(double v) const {
    switch (type_) {
      case Type::kAny: return true;
      case Type::kFinite: return std::isfinite(v);
      case Type::kCustom: return pred_ != nullptr && pred_(v);
      case Type::kOneOf:
      case Type::kCustomText: return false;
      case Type::kInterval: break;
    }
    if (!std::isfinite(v)) return false;
    if (lo_open_ ? !(v > lo_) : !(v >= lo_)) return false;
    if (hi_open_ ? !(v < hi_) : !(v <= hi_)) return false;
    return true;
  }
  bool Accepts(int v) const { return Accepts(static_cast<double>(v)); }
  bool Accepts(const std::string& v) const {
    if (type_ == Type::kAny) return true;
    if (type_ == Type::kCustomText) return text_pred_ != nullptr && text_pred_(v);
    if (type_ != Type::kOneOf) return false;
    for (const std::string& c : choices_)
      if (v == c) return true;
    return false;
  }
  bool Accepts(bool) const { return type_ == Type::kAny; }

  /// Extra words for the error message (why the limit, what 0 means, ...).
  Check Because(std::string note) const {
    Check c = *this;
    c.note_ = std::move(note);
    return c;
  }
  const std::string& note() const { return note_; }
  /// The accepted strings of a OneOf() check (empty for any other).
  const std::vector<std::string>& choices() const { return choices_; }

  /// "<key> must be <rule> (<unit>), got <value> (<note>)".
  template <class T>
  void Require(const T& value, const std::string& key, const char* unit) const {
    if (Accepts(value)) return;
    std::string msg = key + " must be " + Describe();
    const std::string u = unit;
    if (!u.empty() && u != "count" && u != "unitless" && u != "bool") msg += " (" + u + ")";
    msg += ", got " + Show(value);
    if (!note_.empty()) msg += " (" + note_ + ")";
    throw std::invalid_argument(msg);
  }

  /// Compact number text: integers without a fraction, others with 6 digits.
  static std::string Num(double v) {
    if (std::isfinite(v) && v == std::floor(v) && std::fabs(v) < 1e15) return std::to_string(static_cast<int64_t>(v));
    std::ostringstream s;
    s << v;
    return s.str();
  }

 private:
  friend Check Any();
  friend Check Finite();
  friend Check Interval(double lo, double hi, const char* brackets);
  friend Check OneOf(std::vector<std::string> choices, std::string what);
  friend Check Custom(bool (*pred)(double), std::string what);
  friend Check CustomText(bool (*pred)(const std::string&), std::string what);

  static std::string Show(double v) { return Num(v); }
  static std::string Show(int v) { return std::to_string(v); }
  static std::string Show(const std::string& v) { return "'" + v + "'"; }
  static std::string Show(bool v) { return v ? "true" : "false"; }

  Type type_ = Type::kAny;
  double lo_ = -std::numeric_limits<double>::infinity();
  double hi_ = std::numeric_limits<double>::infinity();
  bool lo_open_ = false;
  bool hi_open_ = false;
  std::vector<std::string> choices_;
  bool (*pred_)(double) = nullptr;
  bool (*text_pred_)(const std::string&) = nullptr;
  std::string what_;
  std::string note_;
};

/// No restriction (booleans, free numbers).
inline Check Any() { return Check(); }
/// Any finite number.
inline Check Finite() {
  Check c;
  c.type_ = Check::Type::kFinite;
  return c;
}
/// lo..hi with "[]", "(]", "[)" or "()" brackets; finite.
inline Check Interval(double lo, double hi, const char* brackets) {
  Check c;
  c.type_ = Check::Type::kInterval;
  c.lo_ = lo;
  c.hi_ = hi;
  c.lo_open_ = brackets[0] == '(';
  c.hi_open_ = brackets[1] == ')';
  return c;
}
/// [lo, hi], or with brackets "(]", "[)", "()".
inline Check InRange(double lo, double hi, const char* brackets = "[]") { return Interval(lo, hi, brackets); }
/// > 0 and finite.
inline Check Positive() { return Interval(0.0, std::numeric_limits<double>::infinity(), "()"); }
/// >= lo and finite.
inline Check AtLeast(double lo) { return Interval(lo, std::numeric_limits<double>::infinity(), "[)"); }
/// A string out of `choices`; `what` lists them for the message.
inline Check OneOf(std::vector<std::string> choices, std::string what) {
  Check c;
  c.type_ = Check::Type::kOneOf;
  c.choices_ = std::move(choices);
  c.what_ = std::move(what);
  return c;
}
/// A number for which `pred` is true; `what` completes "must be ...".
inline Check Custom(bool (*pred)(double), std::string what) {
  Check c;
  c.type_ = Check::Type::kCustom;
  c.pred_ = pred;
  c.what_ = std::move(what);
  return c;
}

/// A string for which `pred` is true; `what` completes "must be ...".
inline Check CustomText(bool (*pred)(const std::string&), std::string what) {
  Check c;
  c.type_ = Check::Type::kCustomText;
  c.text_pred_ = pred;
  c.what_ = std::move(what);
  return c;
}

/// Applies every listed field's check; @throws std::invalid_argument naming
/// "<group>.<name>" for the first field that fails.
template <class S>
void ValidateFields(const S& params, const std::string& group) {
  S::Fields([&](const char* name, auto member, const char* unit, const char* /*doc*/, const Check& check) {
    check.Require(params.*member, group + "." + name, unit);
  });
}

}  // namespace dexplore
