#pragma once
/// @file param_table.h
/// The one table of a config object's settable parameters (docs/design.md,
/// "Parameters"): each key ("group.name", or "name" at the top level) with
/// its kind, unit, doc and rule, and the member it sets. A config object
/// builds it from its parameter structs' member lists (param_list.h) with a
/// Groups(v) visitor, so a field is listed once, next to its member.
///
/// The table is the only code that gets, sets, writes and reads parameters:
/// dexplored's config file and --set flags, the Python config (through the
/// bindings) and the swarm launcher's robot files all go through it, and a
/// value is checked once, here: its type, then its field's rule.
///
/// The text is a TOML subset: top-level `key = value` lines, then one
/// `[group]` table per group; `#` comments; strings in double quotes.
/// ToText writes numbers so that they read back bit for bit.

#include <cstdint>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

#include "dexplore/common/param_list.h"

namespace dexplore {

/// A parameter value as a config holds it (Python's bool, int, float, str).
using ParamValue = std::variant<bool, int64_t, double, std::string>;

class ParamTable {
 public:
  enum class Kind { kBool, kInt, kU64, kDouble, kString };

  struct Entry {
    std::string group;  ///< "" for a top-level key
    std::string name;
    Kind kind = Kind::kString;
    std::string unit;
    std::string doc;
    Check check;
    void* target = nullptr;   ///< the member this key sets
    bool alias = false;       ///< a second name of another entry's member: read, never written
    std::string Key() const { return group.empty() ? name : group + "." + name; }
  };

  /// Every field of S's member list as "<group>.<name>", setting the members of `s`.
  template <class S>
  void AddGroup(const std::string& group, S& s) {
    S::Fields([&](const char* name, auto member, const char* unit, const char* doc, const Check& check) {
      Add(group, name, s.*member, unit, doc, check);
    });
  }

  /// One key. T is bool, int, uint64_t, double or std::string.
  template <class T>
  void Add(const std::string& group, const std::string& name, T& member, const char* unit, const char* doc,
           const Check& check = Any()) {
    entries_.push_back({group, name, KindOf<T>(), unit, doc, check, &member, false});
  }

  /// `name` reads into the member of `key` too (never written by ToText).
  void AddAlias(const std::string& name, const std::string& key);

  /// Keys of `group` (or the top-level key `group`) that belong to another
  /// process are accepted by FromText and ignored, e.g. a world's [radio] in a robot's file.
  void Ignore(const std::string& group_or_key) { ignored_.push_back(group_or_key); }

  const std::vector<Entry>& entries() const { return entries_; }
  /// The groups, in the order they were added ("" not included).
  std::vector<std::string> Groups() const;
  bool Has(const std::string& key) const { return Find(key) != nullptr; }
  const Entry* Find(const std::string& key) const;
  /// @throws std::invalid_argument naming the unknown group or key and the known ones.
  const Entry& At(const std::string& key) const;

  ParamValue Get(const std::string& key) const;
  /// The value as ToText writes it.
  std::string GetText(const std::string& key) const;
  /// Sets one key. The value's type must suit the field (an integer for a
  /// double is fine), then the field's rule must accept it.
  /// @throws std::invalid_argument "<key> must be ..., got ..." or for an unknown key.
  void Set(const std::string& key, const ParamValue& value);
  /// Sets one key from text ("0.8", "true", "\"dmce\"" or dmce).
  /// @throws std::invalid_argument if the text does not parse as the field's type.
  void SetText(const std::string& key, const std::string& text);

  /// Every key with its value: top-level keys first, then `[group]` tables.
  std::string ToText() const;
  /// Applies the text's keys in order. @throws std::invalid_argument naming
  /// "<source>:<line>: " and the problem.
  void FromText(const std::string& text, const std::string& source);
  /// FromText on a file. @throws std::runtime_error if it cannot be read.
  void LoadFile(const std::string& path);

 private:
  template <class T>
  static constexpr Kind KindOf() {
    if constexpr (std::is_same_v<T, bool>) return Kind::kBool;
    else if constexpr (std::is_same_v<T, int>) return Kind::kInt;
    else if constexpr (std::is_same_v<T, uint64_t>) return Kind::kU64;
    else if constexpr (std::is_same_v<T, double>) return Kind::kDouble;
    else {
      static_assert(std::is_same_v<T, std::string>, "a parameter is a bool, int, uint64_t, double or std::string");
      return Kind::kString;
    }
  }
  bool Ignored(const std::string& key) const;

  std::vector<Entry> entries_;
  std::vector<std::string> ignored_;
};

/// The table of a config object: every group its Groups(v) visitor lists,
/// v(group_name, params_struct), pointing into `config`.
template <class Config>
ParamTable TableOf(Config& config) {
  ParamTable table;
  config.Groups([&table](const char* group, auto& params) { table.AddGroup(group, params); });
  return table;
}

}  // namespace dexplore
