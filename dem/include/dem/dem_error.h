// The one error type of dem: what is wrong, where (a parameter path or a body), and a hint.
#pragma once
#include <stdexcept>
#include <string>

namespace dem {

class DemError : public std::runtime_error {
 public:
  // What an error is known to come from, so that a command names the right file: the run as a
  // whole (its bodies, walls, step), or the contact law's parameters (the properties).
  enum class Source { unspecified, contact_law };
  DemError(const std::string& what, const std::string& hint = "",
           Source source = Source::unspecified)
      : std::runtime_error(what), hint_(hint), source_(source) {}
  const std::string& hint() const { return hint_; }
  Source source() const { return source_; }

 private:
  std::string hint_;
  Source source_ = Source::unspecified;
};

}  // namespace dem
