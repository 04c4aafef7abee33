#include "dexplore/common/param_table.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace dexplore {

namespace {

std::string Join(const std::vector<std::string>& items) {
  std::string out;
  for (const std::string& s : items) out += (out.empty() ? "" : ", ") + s;
  return out;
}

/// Shortest text that reads back to the same double, always with a '.' or an exponent (a TOML float).
std::string DoubleText(double v) {
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof(buf), v);
  std::string s(buf, res.ptr);
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

std::string Quote(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

std::string Trim(const std::string& s) {
  const size_t b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const size_t e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

/// A quoted string's contents ("..." with \" and \\ escapes, or '...' literally); bare text as it is.
std::string Unquote(const std::string& v) {
  if (v.size() >= 2 && v.front() == '\'' && v.back() == '\'') return v.substr(1, v.size() - 2);
  if (v.size() < 2 || v.front() != '"' || v.back() != '"') return v;
  std::string out;
  for (size_t i = 1; i + 1 < v.size(); ++i) {
    if (v[i] == '\\' && i + 2 < v.size()) ++i;
    out += v[i];
  }
  return out;
}

/// The line without a trailing "# comment" outside quotes.
std::string StripComment(const std::string& line) {
  char quote = 0;
  for (size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quote) {
      if (c == '\\' && quote == '"') ++i;
      else if (c == quote) quote = 0;
    } else if (c == '"' || c == '\'') {
      quote = c;
    } else if (c == '#') {
      return line.substr(0, i);
    }
  }
  return line;
}

std::string Show(const ParamValue& v) {
  if (const bool* b = std::get_if<bool>(&v)) return *b ? "true" : "false";
  if (const int64_t* i = std::get_if<int64_t>(&v)) return std::to_string(*i);
  if (const double* d = std::get_if<double>(&v)) return Check::Num(*d);
  return "'" + std::get<std::string>(v) + "'";
}

[[noreturn]] void Fail(const std::string& message) { throw std::invalid_argument(message); }

[[noreturn]] void CannotRead(const std::string& key, const std::string& text, const char* what) {
  Fail(key + ": cannot read '" + text + "' as " + what);
}

}  // namespace

void ParamTable::AddAlias(const std::string& name, const std::string& key) {
  Entry alias = At(key);
  const size_t dot = name.find('.');
  alias.group = dot == std::string::npos ? "" : name.substr(0, dot);
  alias.name = dot == std::string::npos ? name : name.substr(dot + 1);
  alias.doc = "the same as " + key;
  alias.alias = true;
  entries_.push_back(alias);
}

std::vector<std::string> ParamTable::Groups() const {
  std::vector<std::string> out;
  for (const Entry& e : entries_)
    if (!e.group.empty() && std::find(out.begin(), out.end(), e.group) == out.end()) out.push_back(e.group);
  return out;
}

const ParamTable::Entry* ParamTable::Find(const std::string& key) const {
  for (const Entry& e : entries_)
    if (e.Key() == key) return &e;
  return nullptr;
}

const ParamTable::Entry& ParamTable::At(const std::string& key) const {
  if (const Entry* e = Find(key)) return *e;
  const size_t dot = key.find('.');
  if (dot == std::string::npos) {
    std::vector<std::string> top;
    for (const Entry& e : entries_)
      if (e.group.empty() && !e.alias) top.push_back(e.name);
    Fail("unknown key '" + key + "'; " + (top.empty() ? "" : "top-level keys are " + Join(top) + "; ") +
         "parameters are group.name, with groups " + Join(Groups()));
  }
  const std::string group = key.substr(0, dot);
  std::vector<std::string> names;
  for (const Entry& e : entries_)
    if (e.group == group) names.push_back(e.name);
  if (names.empty()) Fail("unknown parameter group '" + group + "' (in '" + key + "'); known: " + Join(Groups()));
  std::sort(names.begin(), names.end());
  Fail("unknown parameter '" + key + "'; known in [" + group + "]: " + Join(names));
}

ParamValue ParamTable::Get(const std::string& key) const {
  const Entry& e = At(key);
  switch (e.kind) {
    case Kind::kBool: return *static_cast<const bool*>(e.target);
    case Kind::kInt: return int64_t{*static_cast<const int*>(e.target)};
    case Kind::kU64: return static_cast<int64_t>(*static_cast<const uint64_t*>(e.target));
    case Kind::kDouble: return *static_cast<const double*>(e.target);
    case Kind::kString: break;
  }
  return *static_cast<const std::string*>(e.target);
}

std::string ParamTable::GetText(const std::string& key) const {
  const Entry& e = At(key);
  switch (e.kind) {
    case Kind::kBool: return *static_cast<const bool*>(e.target) ? "true" : "false";
    case Kind::kInt: return std::to_string(*static_cast<const int*>(e.target));
    case Kind::kU64: return std::to_string(*static_cast<const uint64_t*>(e.target));
    case Kind::kDouble: return DoubleText(*static_cast<const double*>(e.target));
    case Kind::kString: break;
  }
  return Quote(*static_cast<const std::string*>(e.target));
}

void ParamTable::Set(const std::string& key, const ParamValue& value) {
  const Entry& e = At(key);
  const std::string k = e.Key();
  const std::string got = ", got " + Show(value);
  switch (e.kind) {
    case Kind::kBool: {
      const bool* v = std::get_if<bool>(&value);
      if (v == nullptr) Fail(k + " must be true or false" + got);
      e.check.Require(*v, k, e.unit.c_str());
      *static_cast<bool*>(e.target) = *v;
      return;
    }
    case Kind::kInt: {
      const int64_t* v = std::get_if<int64_t>(&value);
      if (v == nullptr) Fail(k + " must be an integer" + got);
      if (*v < std::numeric_limits<int>::min() || *v > std::numeric_limits<int>::max())
        Fail(k + " must be an integer in [-2147483648, 2147483647]" + got);
      e.check.Require(static_cast<int>(*v), k, e.unit.c_str());
      *static_cast<int*>(e.target) = static_cast<int>(*v);
      return;
    }
    case Kind::kU64: {
      const int64_t* v = std::get_if<int64_t>(&value);
      if (v == nullptr || *v < 0) Fail(k + " must be a non-negative integer" + got);
      *static_cast<uint64_t*>(e.target) = static_cast<uint64_t>(*v);
      return;
    }
    case Kind::kDouble: {
      double v = 0.0;
      if (const double* d = std::get_if<double>(&value)) v = *d;
      else if (const int64_t* i = std::get_if<int64_t>(&value)) v = static_cast<double>(*i);
      else Fail(k + " must be a finite number" + got);
      if (!std::isfinite(v)) Fail(k + " must be a finite number" + got);
      e.check.Require(v, k, e.unit.c_str());
      *static_cast<double*>(e.target) = v;
      return;
    }
    case Kind::kString: {
      const std::string* v = std::get_if<std::string>(&value);
      if (v == nullptr) Fail(k + " must be a string" + got);
      e.check.Require(*v, k, e.unit.c_str());
      *static_cast<std::string*>(e.target) = *v;
      return;
    }
  }
}

void ParamTable::SetText(const std::string& key, const std::string& text_in) {
  const Entry& e = At(key);
  const std::string text = Trim(text_in);
  const auto bad = [&](const char* what) { CannotRead(e.Key(), text, what); };
  errno = 0;
  char* end = nullptr;
  switch (e.kind) {
    case Kind::kBool: {
      std::string v = text;
      std::transform(v.begin(), v.end(), v.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
      if (v == "true" || v == "1" || v == "on" || v == "yes") return Set(key, true);
      if (v == "false" || v == "0" || v == "off" || v == "no") return Set(key, false);
      CannotRead(e.Key(), text, "a boolean (true/false)");
    }
    case Kind::kInt:
    case Kind::kU64: {
      if (e.kind == Kind::kU64 && !text.empty() && text[0] == '-') bad("a non-negative integer");
      const long long v = std::strtoll(text.c_str(), &end, 10);
      if (text.empty() || *end != '\0' || errno != 0) bad("an integer");
      return Set(key, static_cast<int64_t>(v));
    }
    case Kind::kDouble: {
      const double v = std::strtod(text.c_str(), &end);
      if (text.empty() || *end != '\0' || errno != 0 || !std::isfinite(v)) bad("a finite number");
      return Set(key, v);
    }
    case Kind::kString: break;
  }
  Set(key, Unquote(text));
}

std::string ParamTable::ToText() const {
  std::ostringstream out;
  for (const Entry& e : entries_)
    if (e.group.empty() && !e.alias) out << e.name << " = " << GetText(e.Key()) << "\n";
  for (const std::string& group : Groups()) {
    out << "\n[" << group << "]\n";
    for (const Entry& e : entries_)
      if (e.group == group && !e.alias) out << e.name << " = " << GetText(e.Key()) << "\n";
  }
  return out.str();
}

bool ParamTable::Ignored(const std::string& key) const {
  const std::string group = key.substr(0, key.find('.'));
  return std::find(ignored_.begin(), ignored_.end(), group) != ignored_.end();
}

void ParamTable::FromText(const std::string& text, const std::string& source) {
  std::istringstream in(text);
  std::string line, group;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    const std::string stripped = Trim(StripComment(line));
    if (stripped.empty()) continue;
    const std::string where = source + ":" + std::to_string(number) + ": ";
    if (stripped.front() == '[') {
      if (stripped.back() != ']') Fail(where + "a group header looks like [group], got '" + stripped + "'");
      group = Trim(stripped.substr(1, stripped.size() - 2));
      continue;
    }
    const size_t eq = stripped.find('=');
    if (eq == std::string::npos) Fail(where + "expected key = value, got '" + stripped + "'");
    const std::string name = Trim(stripped.substr(0, eq));
    const std::string key = group.empty() ? name : group + "." + name;
    if (Ignored(key)) continue;
    try {
      SetText(key, stripped.substr(eq + 1));
    } catch (const std::invalid_argument& err) {
      Fail(where + err.what());
    }
  }
}

void ParamTable::LoadFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read config file '" + path + "'; check the path");
  std::ostringstream text;
  text << in.rdbuf();
  FromText(text.str(), path);
}

}  // namespace dexplore
