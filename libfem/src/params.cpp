#include "cdem/fem/params.hpp"

#include <cmath>
#include <fstream>
#include <sstream>
#include <utility>

#include "cdem/fem/errors.hpp"

namespace cdem {

bool Range::contains(double v) const {
  if (!std::isfinite(v)) return false;
  const bool above = lo_open ? v > lo : v >= lo;
  const bool below = hi_open ? v < hi : v <= hi;
  return above && below;
}

std::string Range::str() const {
  std::ostringstream os;
  os.precision(12);
  const bool lo_inf = std::isinf(lo), hi_inf = std::isinf(hi);
  if (lo_inf && hi_inf) return "finite";
  if (hi_inf) {
    os << (lo_open ? "> " : ">= ") << lo;
  } else if (lo_inf) {
    os << (hi_open ? "< " : "<= ") << hi;
  } else {
    os << "in " << (lo_open ? "(" : "[") << lo << ", " << hi << (hi_open ? ")" : "]");
  }
  return os.str();
}

Params Params::root(const nlohmann::json& j, const std::string& file, nlohmann::json* resolved) {
  if (!j.is_object()) throw InputError(file + ": the scene must be a JSON object");
  *resolved = nlohmann::json::object();
  return Params(&j, file, "", resolved);
}

void Params::fail(const std::string& key, const std::string& what) const {
  throw InputError(file_ + ": key '" + full(key) + "' " + what);
}

const nlohmann::json* Params::get(const std::string& key) {
  asked_.insert(key);
  const auto it = j_->find(key);
  return it == j_->end() ? nullptr : &*it;
}

bool Params::has(const std::string& key) const { return j_->contains(key); }

namespace {
std::string type_name(const nlohmann::json& j) { return j.type_name(); }
}  // namespace

double Params::number(const std::string& key, double def, Range r) {
  const nlohmann::json* v = get(key);
  double x = def;
  if (v) {
    if (!v->is_number()) fail(key, "must be a number, got " + type_name(*v) + " " + v->dump());
    x = v->get<double>();
  }
  if (!r.contains(x)) {
    std::ostringstream os;
    os.precision(12);
    os << "must be " << r.str() << ", got " << x;
    fail(key, os.str());
  }
  (*out_)[key] = x;
  return x;
}

double Params::number(const std::string& key, Range r) {
  if (!has(key)) fail(key, "is required (a number " + r.str() + ")");
  return number(key, 0.0, r);
}

int Params::integer(const std::string& key, int def, Range r) {
  const nlohmann::json* v = get(key);
  double x = def;
  if (v) {
    if (!v->is_number_integer()) fail(key, "must be an integer, got " + type_name(*v) + " " + v->dump());
    // Check the range on the value as written (as a double, exact far beyond any valid count)
    // before converting, so a huge unsigned value cannot wrap into range.
    x = v->get<double>();
  }
  if (!r.contains(x) || std::abs(x) > 2e9)
    fail(key, "must be " + r.str() + ", got " + (v ? v->dump() : std::to_string(def)));
  (*out_)[key] = static_cast<long long>(x);
  return static_cast<int>(x);
}

bool Params::flag(const std::string& key, bool def) {
  const nlohmann::json* v = get(key);
  bool b = def;
  if (v) {
    if (!v->is_boolean()) fail(key, "must be true or false, got " + v->dump());
    b = v->get<bool>();
  }
  (*out_)[key] = b;
  return b;
}

std::string Params::text(const std::string& key, const std::string& def) {
  const nlohmann::json* v = get(key);
  std::string s = def;
  if (v) {
    if (!v->is_string()) fail(key, "must be a string, got " + type_name(*v) + " " + v->dump());
    s = v->get<std::string>();
  }
  (*out_)[key] = s;
  return s;
}

std::string Params::text(const std::string& key) {
  if (!has(key)) fail(key, "is required (a string)");
  return text(key, "");
}

std::string Params::choice(const std::string& key, const std::string& def, const std::vector<std::string>& allowed) {
  const std::string s = text(key, def);
  for (const auto& a : allowed)
    if (a == s) return s;
  std::string list;
  for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
  fail(key, "must be one of " + list + ", got '" + s + "'");
}

std::vector<double> Params::numbers(const std::string& key, std::size_t count, Range r) {
  if (!has(key)) fail(key, "is required (an array of " + std::to_string(count) + " numbers)");
  const nlohmann::json* v = get(key);
  if (!v->is_array() || (count > 0 && v->size() != count))
    fail(key, "must be an array of " + std::to_string(count) + " numbers, got " + v->dump());
  return numbers(key, std::vector<double>{}, r);
}

std::vector<double> Params::numbers(const std::string& key, const std::vector<double>& def, Range r) {
  const nlohmann::json* v = get(key);
  std::vector<double> out = def;
  if (v) {
    if (!v->is_array()) fail(key, "must be an array of numbers, got " + v->dump());
    out.clear();
    for (std::size_t i = 0; i < v->size(); ++i) {
      if (!(*v)[i].is_number()) fail(key, "entry " + std::to_string(i) + " must be a number, got " + (*v)[i].dump());
      out.push_back((*v)[i].get<double>());
    }
  }
  for (std::size_t i = 0; i < out.size(); ++i)
    if (!r.contains(out[i])) {
      std::ostringstream os;
      os << "entry " << i << " must be " << r.str() << ", got " << out[i];
      fail(key, os.str());
    }
  (*out_)[key] = out;
  return out;
}

std::vector<std::string> Params::texts(const std::string& key, const std::vector<std::string>& def) {
  const nlohmann::json* v = get(key);
  std::vector<std::string> out = def;
  if (v) {
    if (!v->is_array()) fail(key, "must be an array of strings, got " + v->dump());
    out.clear();
    for (const auto& e : *v) {
      if (!e.is_string()) fail(key, "entries must be strings, got " + e.dump());
      out.push_back(e.get<std::string>());
    }
  }
  (*out_)[key] = out;
  return out;
}

Params Params::object(const std::string& key) {
  if (!has(key)) fail(key, "is required (an object)");
  auto o = optional_object(key);
  return *o;
}

std::optional<Params> Params::optional_object(const std::string& key) {
  const nlohmann::json* v = get(key);
  if (!v) return std::nullopt;
  if (!v->is_object()) fail(key, "must be an object, got " + type_name(*v));
  (*out_)[key] = nlohmann::json::object();
  return Params(v, file_, full(key), &(*out_)[key]);
}

std::vector<Params> Params::objects(const std::string& key) {
  const nlohmann::json* v = get(key);
  std::vector<Params> out;
  if (!v) return out;
  if (!v->is_array()) fail(key, "must be an array of objects, got " + type_name(*v));
  (*out_)[key] = nlohmann::json::array();
  for (std::size_t i = 0; i < v->size(); ++i) (*out_)[key].push_back(nlohmann::json::object());
  for (std::size_t i = 0; i < v->size(); ++i) {
    const std::string p = full(key) + "[" + std::to_string(i) + "]";
    if (!(*v)[i].is_object()) throw InputError(file_ + ": key '" + p + "' must be an object");
    out.push_back(Params(&(*v)[i], file_, p, &(*out_)[key][i]));
  }
  return out;
}

std::vector<std::string> Params::keys() const {
  std::vector<std::string> k;
  for (auto it = j_->begin(); it != j_->end(); ++it) k.push_back(it.key());
  return k;
}

Params Params::named(const std::string& name) { return object(name); }

void Params::finish() const {
  for (auto it = j_->begin(); it != j_->end(); ++it)
    if (!asked_.count(it.key())) {
      std::string known;
      for (const auto& a : asked_) known += (known.empty() ? "" : ", ") + a;
      throw InputError(file_ + ": unknown key '" + full(it.key()) + "'" +
                       (known.empty() ? std::string() : " (known here: " + known + ")"));
    }
}

namespace {
// nlohmann reports a syntax error as parse_error and a number beyond a double's range ("1e400") as
// out_of_range; both are the file's fault, so both are InputErrors naming it.
template <class Source>
nlohmann::json parse_json(Source&& source, const std::string& file) {
  try {
    return nlohmann::json::parse(std::forward<Source>(source), nullptr, true, /*ignore_comments=*/true);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(file + ": not valid JSON: " + e.what());
  }
}
}  // namespace

nlohmann::json read_json_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open the scene file");
  return parse_json(in, path);
}

nlohmann::json parse_json_text(const std::string& text, const std::string& file) { return parse_json(text, file); }

}  // namespace cdem
