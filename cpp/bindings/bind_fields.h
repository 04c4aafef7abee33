#pragma once
// Binds a parameter struct's member list (common/param_list.h): one
// def_readwrite per listed field, documented "<doc>, <unit>; must be <rule>",
// and a static param_fields() with the list itself (name, unit, doc, check)
// for Python (dexplore.config, `dexplore run --list-params`, tests).
#include <deque>
#include <string>
#include <utility>

#include "bindings.h"
#include "dexplore/common/param_list.h"

namespace dexplore::bindings {

/// The docstring of a listed field.
inline std::string FieldDoc(const char* unit, const char* doc, const Check& check) {
  std::string out = doc;
  if (*unit != '\0') out += std::string(", ") + unit;
  const std::string rule = check.Describe();
  if (!rule.empty()) out += "; must be " + rule;
  return out;
}

/// Keeps a docstring alive for the module's lifetime.
inline const char* KeepDoc(std::string doc) {
  static std::deque<std::string> docs;
  docs.push_back(std::move(doc));
  return docs.back().c_str();
}

/// def_readwrite for every field of S::Fields, plus S.param_fields().
template <class S, class... Options>
py::class_<S, Options...>& BindFields(py::class_<S, Options...>& cls) {
  S::Fields([&](const char* name, auto member, const char* unit, const char* doc, const Check& check) {
    cls.def_readwrite(name, member, KeepDoc(FieldDoc(unit, doc, check)));
  });
  cls.def_static(
      "param_fields",
      [] {
        py::list out;
        S::Fields([&](const char* name, auto, const char* unit, const char* doc, const Check& check) {
          py::dict f;
          f["name"] = name;
          f["unit"] = unit;
          f["doc"] = doc;
          f["check"] = check.Describe();
          out.append(f);
        });
        return out;
      },
      "the listed fields, in order: [{name, unit, doc, check}] (one member list drives the attributes, "
      "validation and the dexplored keys)");
  return cls;
}

}  // namespace dexplore::bindings
