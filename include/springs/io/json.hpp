#pragma once
/// \file json.hpp
/// Json: a small ordered JSON value for summary.json files (objects keep insertion order, so the
/// same run writes the same bytes).

#include <springs/io/format.hpp>

#include <cstdio>
#include <iterator>
#include <list>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace springs::io {

class Json {
 public:
  enum class Kind { null, boolean, number, string, array, object };

  Json() = default;
  Json(std::nullptr_t) {}
  Json(bool b) : kind_(Kind::boolean), bool_(b) {}
  Json(double x) : kind_(Kind::number), number_(x) {}
  Json(int x) : Json(static_cast<double>(x)) {}
  Json(long x) : Json(static_cast<double>(x)) {}
  Json(long long x) : Json(static_cast<double>(x)) {}
  Json(unsigned x) : Json(static_cast<double>(x)) {}
  Json(unsigned long x) : Json(static_cast<double>(x)) {}
  Json(unsigned long long x) : Json(static_cast<double>(x)) {}
  Json(const char* s) : kind_(Kind::string), string_(s) {}
  Json(std::string s) : kind_(Kind::string), string_(std::move(s)) {}
  Json(const std::vector<double>& values) : kind_(Kind::array) {
    for (double v : values) items_.emplace_back(v);
  }

  static Json array() {
    Json j;
    j.kind_ = Kind::array;
    return j;
  }
  static Json object() {
    Json j;
    j.kind_ = Kind::object;
    return j;
  }

  Kind kind() const { return kind_; }

  /// Object member access, inserting (in order) if absent. A null value becomes an object.
  Json& operator[](const std::string& key) {
    if (kind_ == Kind::null) kind_ = Kind::object;
    if (kind_ != Kind::object) throw std::logic_error("Json: '" + key + "' looked up in a non-object");
    for (auto& m : members_) {
      if (m.first == key) return m.second;
    }
    members_.emplace_back(key, Json());
    return members_.back().second;
  }

  /// Appends to an array. A null value becomes an array.
  Json& push_back(Json value) {
    if (kind_ == Kind::null) kind_ = Kind::array;
    if (kind_ != Kind::array) throw std::logic_error("Json: push_back on a non-array");
    items_.push_back(std::move(value));
    return items_.back();
  }

  const Json* find(const std::string& key) const {
    for (const auto& m : members_) {
      if (m.first == key) return &m.second;
    }
    return nullptr;
  }

  double number() const { return number_; }
  const std::string& string() const { return string_; }
  bool boolean() const { return bool_; }
  std::size_t size() const { return kind_ == Kind::array ? items_.size() : members_.size(); }

  /// Pretty-printed text with two-space indentation and a final newline.
  std::string dump() const {
    std::string out;
    write(out, 0);
    out += '\n';
    return out;
  }

  void save(const std::string& path) const {
    const std::string text = dump();
    std::FILE* f = std::fopen(path.c_str(), "w");
    if (!f) throw std::runtime_error("cannot open " + path + " for writing");
    const bool ok = std::fwrite(text.data(), 1, text.size(), f) == text.size();
    std::fclose(f);
    if (!ok) throw std::runtime_error("write error on " + path);
  }

 private:
  static void write_string(std::string& out, const std::string& s) {
    out += '"';
    for (char ch : s) {
      switch (ch) {
        case '"': out += "\\\""; break;
        case '\\': out += "\\\\"; break;
        case '\n': out += "\\n"; break;
        case '\t': out += "\\t"; break;
        case '\r': out += "\\r"; break;
        default:
          if (static_cast<unsigned char>(ch) < 0x20) {
            char buf[8];
            std::snprintf(buf, sizeof buf, "\\u%04x", ch);
            out += buf;
          } else {
            out += ch;
          }
      }
    }
    out += '"';
  }

  void write(std::string& out, int indent) const {
    const std::string pad(static_cast<std::size_t>(indent + 2), ' ');
    switch (kind_) {
      case Kind::null: out += "null"; break;
      case Kind::boolean: out += bool_ ? "true" : "false"; break;
      case Kind::number:
        // JSON has no NaN or infinity: write them as null.
        if (number_ != number_ || number_ - number_ != 0.0) {
          out += "null";
        } else {
          append_number(out, number_);
        }
        break;
      case Kind::string: write_string(out, string_); break;
      case Kind::array: {
        bool scalars = true;
        for (const auto& it : items_) scalars = scalars && it.kind_ != Kind::array && it.kind_ != Kind::object;
        if (items_.empty()) {
          out += "[]";
        } else if (scalars) {
          out += '[';
          for (auto it = items_.begin(); it != items_.end(); ++it) {
            if (it != items_.begin()) out += ", ";
            it->write(out, indent);
          }
          out += ']';
        } else {
          out += "[\n";
          for (auto it = items_.begin(); it != items_.end(); ++it) {
            out += pad;
            it->write(out, indent + 2);
            out += std::next(it) != items_.end() ? ",\n" : "\n";
          }
          out += std::string(static_cast<std::size_t>(indent), ' ') + ']';
        }
        break;
      }
      case Kind::object: {
        if (members_.empty()) {
          out += "{}";
          break;
        }
        out += "{\n";
        for (auto it = members_.begin(); it != members_.end(); ++it) {
          out += pad;
          write_string(out, it->first);
          out += ": ";
          it->second.write(out, indent + 2);
          out += std::next(it) != members_.end() ? ",\n" : "\n";
        }
        out += std::string(static_cast<std::size_t>(indent), ' ') + '}';
        break;
      }
    }
  }

  Kind kind_ = Kind::null;
  bool bool_ = false;
  double number_ = 0.0;
  std::string string_;
  // std::list: references returned by operator[] and push_back stay valid as members are added.
  std::list<Json> items_;
  std::list<std::pair<std::string, Json>> members_;
};

}  // namespace springs::io
