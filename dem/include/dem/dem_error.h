// The one error type of dem: what is wrong, where (a parameter path or a body), and a hint.
#pragma once
#include <stdexcept>
#include <string>

namespace dem {

class DemError : public std::runtime_error {
 public:
  DemError(const std::string& what, const std::string& hint = "")
      : std::runtime_error(what), hint_(hint) {}
  const std::string& hint() const { return hint_; }

 private:
  std::string hint_;
};

}  // namespace dem
