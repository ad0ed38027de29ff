#pragma once
// Reading one JSON object of a scene file, in the manner of deal.II's ParameterHandler: each
// parameter is asked for once with its default and its range; a missing required key, a wrong
// type, a value out of range, and (at finish()) any key nobody asked for are InputErrors naming
// the file and the key's full path. Every value used, defaults included, is recorded in a
// "resolved" tree that the run prints at its start.
#include <array>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace cdem {

// An interval with open or closed ends, for messages like "must be in (-1, 0.5)".
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = true, hi_open = true;

  static Range any() { return {}; }
  static Range positive() { return {0, std::numeric_limits<double>::infinity(), true, true}; }
  static Range non_negative() { return {0, std::numeric_limits<double>::infinity(), false, true}; }
  static Range closed(double a, double b) { return {a, b, false, false}; }
  static Range open(double a, double b) { return {a, b, true, true}; }
  static Range half_open(double a, double b) { return {a, b, false, true}; }  // [a, b)
  bool contains(double v) const;
  std::string str() const;
};

class Params {
 public:
  // The scene's root object; `resolved` receives every value used.
  static Params root(const nlohmann::json& j, const std::string& file, nlohmann::json* resolved);

  double number(const std::string& key, double def, Range r = Range::any());
  double number(const std::string& key, Range r = Range::any());  // required
  int integer(const std::string& key, int def, Range r = Range::any());
  bool flag(const std::string& key, bool def);
  std::string text(const std::string& key, const std::string& def);
  std::string text(const std::string& key);  // required
  std::string choice(const std::string& key, const std::string& def, const std::vector<std::string>& allowed);
  std::vector<double> numbers(const std::string& key, std::size_t count, Range r = Range::any());  // required
  std::vector<double> numbers(const std::string& key, const std::vector<double>& def, Range r = Range::any());
  std::vector<std::string> texts(const std::string& key, const std::vector<std::string>& def);

  bool has(const std::string& key) const;
  Params object(const std::string& key);                  // required object
  std::optional<Params> optional_object(const std::string& key);
  std::vector<Params> objects(const std::string& key);    // array of objects, empty if absent
  // The keys of an object whose keys are names (e.g. "materials": {"rock": {...}}).
  std::vector<std::string> keys() const;
  Params named(const std::string& name);                  // child object by a name from keys()

  // Rejects any key that was not asked for.
  void finish() const;
  // An InputError naming this object's file and `key`.
  [[noreturn]] void fail(const std::string& key, const std::string& what) const;

  const std::string& path() const { return path_; }
  const std::string& file() const { return file_; }

 private:
  Params(const nlohmann::json* j, std::string file, std::string path, nlohmann::json* resolved)
      : j_(j), file_(std::move(file)), path_(std::move(path)), out_(resolved) {}
  const nlohmann::json* get(const std::string& key);
  std::string full(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

  const nlohmann::json* j_;
  std::string file_, path_;
  nlohmann::json* out_;
  std::set<std::string> asked_;
};

// Parses a JSON file (InputError naming the file and line on a syntax error).
nlohmann::json read_json_file(const std::string& path);
// The same for a scene held in memory; `file` names it in the messages.
nlohmann::json parse_json_text(const std::string& text, const std::string& file);

}  // namespace cdem
