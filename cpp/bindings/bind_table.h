#pragma once
// Binds a config object's parameter table (common/param_table.h) as methods of
// its class: get, set, has, keys, groups, fields, to_text, from_text and
// load_file. Python's config is file I/O over these; every check is the table's.
#include <pybind11/stl.h>

#include <string>
#include <vector>

#include "bindings.h"
#include "dexplore/common/param_table.h"

namespace dexplore::bindings {

/// The rule a value's type must follow, completing "<key> must be ...".
inline const char* KindRule(ParamTable::Kind kind) {
  switch (kind) {
    case ParamTable::Kind::kBool: return "true or false";
    case ParamTable::Kind::kInt: return "an integer";
    case ParamTable::Kind::kU64: return "a non-negative integer";
    case ParamTable::Kind::kDouble: return "a finite number";
    case ParamTable::Kind::kString: break;
  }
  return "a string";
}

/// A Python bool, int (or integer-like), float or str as a ParamValue.
/// @throws py::value_error naming the key and its type's rule for anything else.
inline ParamValue ToParamValue(const ParamTable& table, const std::string& key, const py::handle& value) {
  if (PyBool_Check(value.ptr())) return value.cast<bool>();
  if (PyLong_Check(value.ptr()) || (PyIndex_Check(value.ptr()) && !PyFloat_Check(value.ptr()))) {
    int overflow = 0;
    const long long v = PyLong_AsLongLongAndOverflow(py::reinterpret_steal<py::object>(PyNumber_Index(value.ptr())).ptr(), &overflow);
    if (overflow == 0) return static_cast<int64_t>(v);
  } else if (PyFloat_Check(value.ptr()) || py::hasattr(value, "__float__") && !py::isinstance<py::str>(value)) {
    return value.cast<double>();
  } else if (py::isinstance<py::str>(value)) {
    return value.cast<std::string>();
  }
  throw py::value_error(key + " must be " + KindRule(table.At(key).kind) + ", got " +
                        py::repr(value).cast<std::string>());
}

template <class Owner, class... Options>
py::class_<Owner, Options...>& BindTable(py::class_<Owner, Options...>& cls) {
  cls.def(
         "set",
         [](Owner& self, const std::string& key, const py::handle& value) {
           ParamTable table = self.Table();
           table.Set(key, ToParamValue(table, key, value));
         },
         py::arg("key"), py::arg("value"),
         "set one parameter, 'group.name' (or a top-level key) = bool, int, float or str; raises ValueError "
         "naming the key and the rule (or the known keys)")
      .def(
          "set_text", [](Owner& self, const std::string& key, const std::string& text) { self.Table().SetText(key, text); },
          py::arg("key"), py::arg("text"), "set one parameter from its text, as a config file writes it")
      .def(
          "get", [](Owner& self, const std::string& key) { return self.Table().Get(key); }, py::arg("key"),
          "the value of one parameter; raises ValueError for an unknown key")
      .def(
          "has", [](Owner& self, const std::string& key) { return self.Table().Has(key); }, py::arg("key"),
          "whether the table has this key")
      .def(
          "keys",
          [](Owner& self) {
            std::vector<std::string> out;
            const ParamTable table = self.Table();  // named: a range-for over a temporary's member would dangle
            for (const ParamTable::Entry& e : table.entries())
              if (!e.alias) out.push_back(e.Key());
            return out;
          },
          "every key, in table order")
      .def(
          "groups", [](Owner& self) { return self.Table().Groups(); }, "the parameter groups, in table order")
      .def(
          "fields",
          [](Owner& self) {
            const ParamTable table = self.Table();
            py::list out;
            for (const ParamTable::Entry& e : table.entries()) {
              if (e.alias) continue;
              py::dict f;
              f["group"] = e.group;
              f["name"] = e.name;
              f["value"] = table.Get(e.Key());
              f["unit"] = e.unit;
              f["check"] = e.check.Describe();
              f["doc"] = e.doc;
              out.append(f);
            }
            return out;
          },
          "every parameter: [{group, name, value, unit, check, doc}], in table order")
      .def(
          "to_text", [](Owner& self) { return self.Table().ToText(); },
          "every key with its value, as config text (TOML; numbers read back bit for bit)")
      .def(
          "from_text",
          [](Owner& self, const std::string& text, const std::string& source) { self.Table().FromText(text, source); },
          py::arg("text"), py::arg("source") = "config",
          "apply config text (what to_text writes); raises ValueError naming source:line and the problem")
      .def(
          "load_file", [](Owner& self, const std::string& path) { self.Table().LoadFile(path); }, py::arg("path"),
          "apply a config file");
  return cls;
}

}  // namespace dexplore::bindings
