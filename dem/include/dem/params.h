// A parameter dictionary (pbrt-v4 style): plain values with the place each came from, handed to
// factories that take what they need by name; any key nobody took is an error naming its place.
// tools/ fills it from JSON; dem itself parses no files.
#pragma once
#include <map>
#include <memory>
#include <string>
#include <variant>
#include <vector>

namespace dem {

class Params;

struct ParamValue {
  using List = std::vector<ParamValue>;
  std::variant<std::monostate, bool, double, std::string, List, std::shared_ptr<Params>> value;
  std::string where;  // "scenario.json: /contact/kn_N_m"
};

class Params {
 public:
  explicit Params(std::string where = "") : where_(std::move(where)) {}
  void set(const std::string& key, ParamValue v) { entries_[key] = Entry{std::move(v), false}; }
  const std::string& where() const { return where_; }
  bool has(const std::string& key) const { return entries_.count(key) > 0; }
  bool is_dict(const std::string& key) const;

  // Each getter marks the key as used and throws DemError naming the place for a wrong type.
  double number(const std::string& key) const;  // required
  double number(const std::string& key, double fallback) const;
  // A count, a seed, a number of steps: a whole number in [min, max] (a fraction or a value
  // beyond an int's range was truncated or overflowed by a cast).
  // (The hint, unless given: "e.g. " the fallback.)
  long long whole_number(const std::string& key, long long fallback, long long min, long long max,
                         const std::string& hint = "") const;
  bool flag(const std::string& key, bool fallback) const;
  std::string text(const std::string& key) const;
  std::string text(const std::string& key, const std::string& fallback) const;
  std::vector<double> numbers(const std::string& key) const;  // a list of numbers
  std::vector<double> numbers(const std::string& key, std::vector<double> fallback) const;
  std::vector<std::vector<double>> rows(const std::string& key) const;  // a list of lists
  const Params& dict(const std::string& key) const;                     // a nested dictionary
  const Params* dict_or_null(const std::string& key) const;
  std::vector<const Params*> dicts(const std::string& key) const;  // a list of dictionaries
  // Where key came from (for messages).
  std::string where_of(const std::string& key) const;

  // Throws DemError naming the first key no getter took, here or in any nested dictionary used.
  void reject_unused(const std::string& doc = "docs/scenario.md") const;

 private:
  struct Entry {
    ParamValue v;
    mutable bool used;
  };
  const Entry& get(const std::string& key) const;
  std::map<std::string, Entry> entries_;
  std::string where_;
};

}  // namespace dem
