#include "calib/joint_method.hpp"

#include "core/error.hpp"

namespace bodytwin::calib {

std::string to_string(JointMethod m) {
  switch (m) {
    case JointMethod::Score:
      return "score";
    case JointMethod::Sphere:
      return "sphere";
    case JointMethod::Sara:
      return "sara";
  }
  return "score";
}

JointMethod parse_joint_method(const std::string& text, const std::string& what) {
  if (text == "score") return JointMethod::Score;
  if (text == "sphere") return JointMethod::Sphere;
  if (text == "sara") return JointMethod::Sara;
  throw InputError(what + ": '" + text + "' is not one of score, sphere, sara");
}

}  // namespace bodytwin::calib
