#pragma once
/// \file describe.hpp
/// Results that describe themselves. Every result, sample and row type of the library comes
/// with one field table, a free function found by argument-dependent lookup:
///
///   template <class F> void describe(F& f, const FrictionFit& x) {
///     f.answer("mu", x.mu, x.mu_error, "1", "friction coefficient -a/g from the fit of v_cm(t)");
///     f.field("points", x.fit.points, "1", "samples in the fit");
///     f.group("phases", x.phases, "the decelerating phase and the creep after it");
///   }
///
/// Each line is one field: its name, its value (the getter), its unit ("1" for a pure number,
/// "" for text and flags; dimension words such as "length/time", written out for the run's unit
/// system by units.hpp) and what it means. Everything the project writes about a result is
/// generated from that one table by a visitor F: the summary.json block, the CSV header and
/// rows, the console's answer block and the schema that the plotting tool and the docs read.
/// A visitor F offers
///   f.field(name, value, unit, description)          a measured or derived quantity;
///   f.answer(name, value, unit, description)         the same, one of the run's answers
///                                                     (printed in the console's answer block);
///   f.answer(name, value, error, unit, description)  an answer with its error (a standard
///                                                     error, or for a deterministic answer
///                                                     its discretisation error, as its
///                                                     description says), written as `name`
///                                                     and `name_error`;
///   f.group(name, sub, description)                  a nested result: `describe(f, sub)`, or
///                                                     a callable `sub(f)` for an inline group;
///   f.list(name, items, description)                 a std::vector of described items;
///   f.optional(name, item, description)              a std::optional of a described item,
///                                                     left out when empty.
/// A field's value is a number (double or an integer type), bool, text, std::vector<double>,
/// an Eigen vector (written as a list) or std::optional of a number (null when empty).
/// The visitors that write JSON live with the apps (the library does not depend on a JSON
/// library); the CSV visitors are here, since experiments write their time series themselves.

#include <springs/io/csv_writer.hpp>
#include <springs/io/units.hpp>

#include <cmath>
#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace springs::io {

namespace detail {

/// Is `S` a callable inline group (f.group(name, [&](auto& g) { ... }, description))?
template <class S, class F, class = void>
struct is_inline_group : std::false_type {};
template <class S, class F>
struct is_inline_group<S, F, std::void_t<decltype(std::declval<const S&>()(std::declval<F&>()))>> : std::true_type {};

/// Is `T` a std::optional (of a number: a field that may have no value)?
template <class T>
struct is_optional_value : std::false_type {};
template <class T>
struct is_optional_value<std::optional<T>> : std::true_type {};

}  // namespace detail

/// Calls describe(f, sub), or sub(f) for an inline group: what every visitor's group() does.
template <class F, class S>
void describe_group(F& f, const S& sub) {
  if constexpr (detail::is_inline_group<S, F>::value) {
    sub(f);
  } else {
    describe(f, sub);
  }
}

/// A row type's columns: "name [unit]" for every field, in order, the unit written for the
/// run's unit system (units.hpp). CSV rows are flat: each field is one number (groups, lists and
/// text are refused when the header is built).
class CsvHeaderVisitor {
 public:
  explicit CsvHeaderVisitor(UnitSystem units = UnitSystem::normalised) : units_(units) {}
  std::vector<std::string> names;

  template <class T>
  void field(const char* name, const T&, const char* unit, const char*) {
    static_assert(std::is_arithmetic_v<T>, "a CSV column holds one number");
    names.push_back(std::string(name) + " [" + unit_label(unit, units_) + "]");
  }
  template <class T>
  void answer(const char* name, const T& value, const char* unit, const char* description) {
    field(name, value, unit, description);
  }
  /// An answer with its error: two columns, name and name_error, in the same unit.
  void answer(const char* name, double value, double, const char* unit, const char* description) {
    field(name, value, unit, description);
    field((std::string(name) + "_error").c_str(), value, unit, description);
  }

 private:
  UnitSystem units_;
};

/// Fills one row's numbers into a caller's buffer, without allocating (rows are written from
/// inside the step loop).
class CsvRowVisitor {
 public:
  CsvRowVisitor(double* values, std::size_t capacity) : values_(values), capacity_(capacity) {}

  template <class T>
  void field(const char*, const T& value, const char*, const char*) {
    if (count_ == capacity_) throw std::logic_error("CSV row wider than its buffer");
    values_[count_++] = static_cast<double>(value);
  }
  template <class T>
  void answer(const char* name, const T& value, const char* unit, const char* description) {
    field(name, value, unit, description);
  }
  void answer(const char* name, double value, double error, const char* unit, const char* description) {
    field(name, value, unit, description);
    field(name, error, unit, description);
  }
  std::size_t count() const { return count_; }

 private:
  double* values_;
  std::size_t capacity_;
  std::size_t count_ = 0;
};

/// The CSV header of row type Row, from its field table (a default Row gives the columns).
template <class Row>
std::vector<std::string> csv_columns(const Row& prototype = Row{}, UnitSystem units = UnitSystem::normalised) {
  CsvHeaderVisitor v(units);
  describe(v, prototype);
  return v.names;
}

/// The widest row any app writes; a wider row type is refused by CsvRowVisitor.
inline constexpr std::size_t max_csv_columns = 64;

/// Writes one row of `csv` from a described Row (no allocation).
template <class Row>
void write_row(CsvWriter& csv, const Row& row) {
  double values[max_csv_columns];
  CsvRowVisitor v(values, max_csv_columns);
  describe(v, row);
  csv.row(values, v.count());
}

/// Opens `path` with the columns of Row.
template <class Row>
void open_table(CsvWriter& csv, const std::string& path, const Row& prototype = Row{},
                UnitSystem units = UnitSystem::normalised) {
  csv.open(path, csv_columns(prototype, units));
}

/// Collects the answers of a result that have no value: a number that is NaN or infinite (or
/// whose error is), an empty text. An empty std::optional is an answer ("it did not happen":
/// the marble never settled), a present one is checked like a number. A run whose answers are
/// missing has not answered, whatever else it did (apps end it with a status naming them).
class MissingAnswerVisitor {
 public:
  explicit MissingAnswerVisitor(std::string prefix = "") : prefix_(std::move(prefix)) {}
  std::vector<std::string> names;  ///< dotted names, e.g. "c.by_dt[2].decay_time_numeric"

  template <class T>
  void field(const char*, const T&, const char*, const char*) {}
  template <class T>
  void answer(const char* name, const T& value, const char*, const char*) {
    if (!has_value(value)) names.push_back(prefix_ + name);
  }
  void answer(const char* name, double value, double error, const char*, const char*) {
    if (!has_value(value) || !has_value(error)) names.push_back(prefix_ + name);
  }
  template <class S>
  void group(const char* name, const S& sub, const char*) {
    MissingAnswerVisitor g(prefix_ + name + ".");
    describe_group(g, sub);
    names.insert(names.end(), g.names.begin(), g.names.end());
  }
  template <class S>
  void list(const char* name, const std::vector<S>& items, const char*) {
    for (std::size_t i = 0; i < items.size(); ++i) {
      MissingAnswerVisitor g(prefix_ + name + "[" + std::to_string(i) + "].");
      describe(g, items[i]);
      names.insert(names.end(), g.names.begin(), g.names.end());
    }
  }
  /// An optional group is left out when empty, by design: only its answers when present count.
  template <class S>
  void optional(const char* name, const std::optional<S>& item, const char* description) {
    if (item) group(name, *item, description);
  }

 private:
  template <class T>
  static bool has_value(const T& value) {
    if constexpr (std::is_floating_point_v<T>) {
      return std::isfinite(value);
    } else if constexpr (std::is_convertible_v<T, std::string>) {
      return !std::string(value).empty();
    } else if constexpr (detail::is_optional_value<T>::value) {
      return !value.has_value() || has_value(*value);
    } else {
      return true;  // integers, flags, vectors: always a value
    }
  }
  std::string prefix_;
};

/// The answers of `r` that have no value (MissingAnswerVisitor), by dotted name below `prefix`.
template <class R>
std::vector<std::string> missing_answers(const R& r, const std::string& prefix = "") {
  MissingAnswerVisitor v(prefix);
  describe(v, r);
  return v.names;
}

}  // namespace springs::io
