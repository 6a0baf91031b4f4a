#include "dem/params.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "dem/dem_error.h"

namespace dem {

const Params::Entry& Params::get(const std::string& key) const {
  auto it = entries_.find(key);
  if (it == entries_.end())
    throw DemError(where_ + ": missing key '" + key + "'", "it is required here");
  it->second.used = true;
  return it->second;
}

bool Params::is_dict(const std::string& key) const {
  auto it = entries_.find(key);
  return it != entries_.end() &&
         std::holds_alternative<std::shared_ptr<Params>>(it->second.v.value);
}

std::string Params::where_of(const std::string& key) const {
  auto it = entries_.find(key);
  return it == entries_.end() ? where_ + "/" + key : it->second.v.where;
}

double Params::number(const std::string& key) const {
  const Entry& e = get(key);
  if (const double* d = std::get_if<double>(&e.v.value)) {
    if (!std::isfinite(*d))
      throw DemError(e.v.where + ": not a finite number", "NaN and Inf are not allowed");
    return *d;
  }
  throw DemError(e.v.where + ": must be a number", "e.g. 0.5");
}
double Params::number(const std::string& key, double fallback) const {
  return has(key) ? number(key) : fallback;
}

long long Params::whole_number(const std::string& key, long long fallback, long long min,
                               long long max, const std::string& hint) const {
  if (!has(key)) return fallback;
  const double d = number(key);
  if (!(d >= static_cast<double>(min) && d <= static_cast<double>(max) && d == std::floor(d)))
    throw DemError(where_of(key) + ": must be a whole number from " + std::to_string(min) + " to " +
                       std::to_string(max),
                   hint.empty() ? "e.g. " + std::to_string(std::clamp(fallback, min, max)) : hint);
  return static_cast<long long>(d);
}

bool Params::flag(const std::string& key, bool fallback) const {
  if (!has(key)) return fallback;
  const Entry& e = get(key);
  if (const bool* b = std::get_if<bool>(&e.v.value)) return *b;
  throw DemError(e.v.where + ": must be true or false", "a JSON boolean");
}

std::string Params::text(const std::string& key) const {
  const Entry& e = get(key);
  if (const std::string* s = std::get_if<std::string>(&e.v.value)) return *s;
  throw DemError(e.v.where + ": must be a string", "e.g. \"linear\"");
}
std::string Params::text(const std::string& key, const std::string& fallback) const {
  return has(key) ? text(key) : fallback;
}

std::vector<double> Params::numbers(const std::string& key) const {
  const Entry& e = get(key);
  const auto* list = std::get_if<ParamValue::List>(&e.v.value);
  if (!list) throw DemError(e.v.where + ": must be a list of numbers", "e.g. [0, 0, -9.81]");
  std::vector<double> out;
  for (const ParamValue& v : *list) {
    const double* d = std::get_if<double>(&v.value);
    if (!d) throw DemError(v.where + ": must be a number", "a list of numbers is expected");
    if (!std::isfinite(*d))
      throw DemError(v.where + ": not a finite number", "NaN and Inf are not allowed");
    out.push_back(*d);
  }
  return out;
}
std::vector<double> Params::numbers(const std::string& key, std::vector<double> fallback) const {
  return has(key) ? numbers(key) : fallback;
}

std::vector<std::vector<double>> Params::rows(const std::string& key) const {
  const Entry& e = get(key);
  const auto* list = std::get_if<ParamValue::List>(&e.v.value);
  if (!list) throw DemError(e.v.where + ": must be a list of lists", "e.g. [[0, 0, 0, 0.01]]");
  std::vector<std::vector<double>> out;
  for (const ParamValue& row : *list) {
    const auto* inner = std::get_if<ParamValue::List>(&row.value);
    if (!inner) throw DemError(row.where + ": must be a list of numbers", "e.g. [0, 0, 0, 0.01]");
    std::vector<double> r;
    for (const ParamValue& v : *inner) {
      const double* d = std::get_if<double>(&v.value);
      if (!d || !std::isfinite(*d))
        throw DemError(v.where + ": must be a finite number", "check the value");
      r.push_back(*d);
    }
    out.push_back(r);
  }
  return out;
}

const Params& Params::dict(const std::string& key) const {
  const Entry& e = get(key);
  if (const auto* p = std::get_if<std::shared_ptr<Params>>(&e.v.value)) return **p;
  throw DemError(e.v.where + ": must be an object", "e.g. {\"model\": \"none\"}");
}
const Params* Params::dict_or_null(const std::string& key) const {
  return has(key) ? &dict(key) : nullptr;
}

std::vector<const Params*> Params::dicts(const std::string& key) const {
  const Entry& e = get(key);
  const auto* list = std::get_if<ParamValue::List>(&e.v.value);
  if (!list) throw DemError(e.v.where + ": must be a list of objects", "e.g. [{...}]");
  std::vector<const Params*> out;
  for (const ParamValue& v : *list) {
    const auto* p = std::get_if<std::shared_ptr<Params>>(&v.value);
    if (!p) throw DemError(v.where + ": must be an object", "each entry is {...}");
    out.push_back(p->get());
  }
  return out;
}

void Params::reject_unused(const std::string& doc) const {
  for (const auto& [key, e] : entries_) {
    if (!e.used)
      throw DemError(e.v.where + ": unknown key '" + key + "'", "check the spelling; see " + doc);
    if (const auto* p = std::get_if<std::shared_ptr<Params>>(&e.v.value)) (*p)->reject_unused(doc);
    if (const auto* list = std::get_if<ParamValue::List>(&e.v.value))
      for (const ParamValue& v : *list)
        if (const auto* q = std::get_if<std::shared_ptr<Params>>(&v.value))
          (*q)->reject_unused(doc);
  }
}

}  // namespace dem
