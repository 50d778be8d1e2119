#pragma once
/// \file results.hpp
/// The app side of the library's self-describing results (springs/io/describe.hpp): from a
/// result's one field table, its summary.json block (to_json), its schema (schema_of: name,
/// unit, description and kind of every field, for schema.json, the plotting tool and the docs)
/// and the console's answer block (answer_lines).

#include "json.hpp"

#include <springs/io/describe.hpp>
#include <springs/io/format.hpp>

#include <Eigen/Core>

#include <cmath>
#include <cstdint>
#include <optional>
#include <sstream>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace springs::app {

namespace detail {

template <class T>
struct is_eigen_vector : std::is_base_of<Eigen::MatrixBase<T>, T> {};
template <class T>
struct is_optional : std::false_type {};
template <class T>
struct is_optional<std::optional<T>> : std::true_type {};

/// A field's value as JSON: Eigen vectors as lists, an empty optional as null.
template <class T>
Json json_value(const T& v) {
  if constexpr (is_eigen_vector<T>::value) {
    return Json(std::vector<double>(v.data(), v.data() + v.size()));
  } else if constexpr (is_optional<T>::value) {
    return v ? json_value(*v) : Json(nullptr);
  } else {
    return Json(v);
  }
}

/// The kind of a field's value, for the schema.
template <class T>
const char* kind_name() {
  if constexpr (std::is_same_v<T, bool>) {
    return "flag";
  } else if constexpr (std::is_integral_v<T>) {
    return "integer";
  } else if constexpr (std::is_floating_point_v<T>) {
    return "number";
  } else if constexpr (std::is_convertible_v<T, std::string>) {
    return "text";
  } else if constexpr (is_optional<T>::value) {
    return kind_name<typename T::value_type>();
  } else {
    return "list of numbers";
  }
}

}  // namespace detail

/// Writes a described result as a JSON object, keys in the table's order.
class JsonVisitor {
 public:
  Json out = Json::object();

  template <class T>
  void field(const char* name, const T& value, const char*, const char*) {
    out[name] = detail::json_value(value);
  }
  template <class T>
  void answer(const char* name, const T& value, const char* unit, const char* description) {
    field(name, value, unit, description);
  }
  void answer(const char* name, double value, double error, const char*, const char*) {
    out[name] = value;
    out[std::string(name) + "_error"] = error;
  }
  template <class S>
  void group(const char* name, const S& sub, const char*) {
    JsonVisitor g;
    io::describe_group(g, sub);
    out[name] = std::move(g.out);
  }
  template <class S>
  void list(const char* name, const std::vector<S>& items, const char*) {
    Json a = Json::array();
    for (const auto& item : items) {
      JsonVisitor g;
      describe(g, item);
      a.push_back(std::move(g.out));
    }
    out[name] = std::move(a);
  }
  template <class S>
  void optional(const char* name, const std::optional<S>& item, const char* description) {
    if (item) group(name, *item, description);
  }
};

template <class R>
Json to_json(const R& r) {
  JsonVisitor v;
  describe(v, r);
  return std::move(v.out);
}

/// The schema of a described result: for every field its name, unit, description and kind
/// ("number", "integer", "flag", "text", "list of numbers", "group", "list", "optional");
/// answers are marked, and so are the fields whose null means "it did not happen" (may_be_null). Built from a prototype (a default value): the table, not the data.
class SchemaVisitor {
 public:
  explicit SchemaVisitor(io::UnitSystem units = io::UnitSystem::normalised) : units_(units) {}
  Json fields = Json::array();

  template <class T>
  void field(const char* name, const T&, const char* unit, const char* description) {
    fields.push_back(entry(name, detail::kind_name<T>(), unit, description));
    if constexpr (detail::is_optional<T>::value) fields.back()["may_be_null"] = true;  // null: it did not happen
  }
  template <class T>
  void answer(const char* name, const T& value, const char* unit, const char* description) {
    field(name, value, unit, description);
    fields.back()["answer"] = true;
  }
  void answer(const char* name, double value, double, const char* unit, const char* description) {
    answer(name, value, unit, description);
    fields.back()["error"] = std::string(name) + "_error";
    fields.push_back(entry((std::string(name) + "_error").c_str(), "number", unit,
                           ("error of " + std::string(name) + ", as its description says").c_str()));
  }
  template <class S>
  void group(const char* name, const S& sub, const char* description) {
    SchemaVisitor g(units_);
    io::describe_group(g, sub);
    Json e = entry(name, "group", "", description);
    e["fields"] = std::move(g.fields);
    fields.push_back(std::move(e));
  }
  template <class S>
  void list(const char* name, const std::vector<S>& items, const char* description) {
    SchemaVisitor g(units_);
    describe(g, items.empty() ? S{} : items.front());
    Json e = entry(name, "list", "", description);
    e["fields"] = std::move(g.fields);
    fields.push_back(std::move(e));
  }
  template <class S>
  void optional(const char* name, const std::optional<S>& item, const char* description) {
    group(name, item ? *item : S{}, description);
    fields.back()["kind"] = "optional";
  }

 private:
  Json entry(const char* name, const char* kind, const char* unit, const char* description) const {
    Json e = Json::object();
    e["name"] = name;
    e["kind"] = kind;
    if (*unit) e["unit"] = io::unit_label(unit, units_);
    e["description"] = description;
    return e;
  }
  io::UnitSystem units_;
};

template <class R>
Json schema_of(const R& prototype, io::UnitSystem units = io::UnitSystem::normalised) {
  SchemaVisitor v(units);
  describe(v, prototype);
  return std::move(v.fields);
}

/// The columns of a CSV file of row type Row, for the schema.
template <class Row>
Json csv_schema(const Row& prototype = Row{}, io::UnitSystem units = io::UnitSystem::normalised) {
  return schema_of(prototype, units);
}

/// The answers of a described result as console lines, "  friction.mu = 0.17 +- 0.02", with
/// the unit in brackets (none for a pure number); an answer in words (a text field named
/// "answer") as its own paragraph.
class AnswerPrinter {
 public:
  explicit AnswerPrinter(std::string prefix = "", io::UnitSystem units = io::UnitSystem::normalised)
      : prefix_(std::move(prefix)), units_(units) {}
  std::vector<std::string> lines;

  template <class T>
  void field(const char*, const T&, const char*, const char*) {}
  template <class T>
  void answer(const char* name, const T& value, const char* unit, const char*) {
    if constexpr (std::is_convertible_v<T, std::string>) {
      std::string text(value);
      while (!text.empty() && text.back() == '\n') text.pop_back();
      if (std::string(name) != "answer") {
        lines.push_back("  " + prefix_ + name + " = " + text);
      } else {  // the paragraph, under the name of the group it answers for ("d: The spring rotates ...")
        lines.push_back("  " + (prefix_.empty() ? text : prefix_.substr(0, prefix_.size() - 1) + ": " + text));
      }
    } else {
      lines.push_back("  " + prefix_ + name + " = " + text(value) + unit_text(unit));
    }
  }
  /// An error of exactly 0 is an estimate the data could not give (the field tables write 0
  /// there, as their descriptions say): printed as such, never as "+- 0".
  void answer(const char* name, double value, double error, const char* unit, const char*) {
    lines.push_back("  " + prefix_ + name + " = " + text(value) +
                    (error == 0.0 ? std::string(" (no error estimate)") : " +- " + text(error)) + unit_text(unit));
  }
  template <class S>
  void group(const char* name, const S& sub, const char*) {
    AnswerPrinter g(prefix_ + name + ".", units_);
    io::describe_group(g, sub);
    lines.insert(lines.end(), g.lines.begin(), g.lines.end());
  }
  template <class S>
  void list(const char* name, const std::vector<S>& items, const char*) {
    for (std::size_t i = 0; i < items.size(); ++i) {
      AnswerPrinter g(prefix_ + name + "[" + std::to_string(i) + "].", units_);
      describe(g, items[i]);
      lines.insert(lines.end(), g.lines.begin(), g.lines.end());
    }
  }
  template <class S>
  void optional(const char* name, const std::optional<S>& item, const char* description) {
    if (item) group(name, *item, description);
  }

 private:
  template <class T>
  static std::string text(const T& value) {
    if constexpr (std::is_same_v<T, bool>) {
      return value ? "yes" : "no";
    } else if constexpr (detail::is_optional<T>::value) {
      return value ? text(*value) : std::string("none");
    } else if constexpr (detail::is_eigen_vector<T>::value || std::is_same_v<T, std::vector<double>>) {
      std::string s = "(";
      for (Eigen::Index i = 0; i < static_cast<Eigen::Index>(value.size()); ++i) {
        s += (i ? ", " : "") + text(static_cast<double>(value[i]));
      }
      return s + ")";
    } else {
      std::ostringstream s;
      s << value;  // six significant digits, as the reports always were
      return s.str();
    }
  }
  std::string unit_text(const char* unit) const {
    const std::string u = unit;
    return u.empty() || u == "1" ? "" : " [" + io::unit_label(u, units_) + "]";
  }
  std::string prefix_;
  io::UnitSystem units_;
};

template <class R>
std::vector<std::string> answer_lines(const R& r, const std::string& prefix = "",
                                      io::UnitSystem units = io::UnitSystem::normalised) {
  AnswerPrinter p(prefix, units);
  describe(p, r);
  return p.lines;
}

}  // namespace springs::app
